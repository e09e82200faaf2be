// A 2D point / vector over any ordered field FT (double, mpq_class, ...).
#pragma once

#include <cmath>
#include <utility>

#include "core/rational.hpp"

namespace bguard {

template <class FT>
struct Vec2 {
  FT x{}, y{};
  Vec2() = default;
  Vec2(FT x_, FT y_) : x(std::move(x_)), y(std::move(y_)) {}
  // gmpxx does not declare its moves noexcept (they cannot fail: GMP aborts
  // on allocation failure), so std::vector
  // would copy every exact point when it grows. Declared noexcept here.
  Vec2(const Vec2&) = default;
  Vec2(Vec2&&) noexcept = default;
  Vec2& operator=(const Vec2&) = default;
  Vec2& operator=(Vec2&&) noexcept = default;

  friend Vec2 operator+(const Vec2& a, const Vec2& b) { return {FT(a.x + b.x), FT(a.y + b.y)}; }
  friend Vec2 operator-(const Vec2& a, const Vec2& b) { return {FT(a.x - b.x), FT(a.y - b.y)}; }
  friend Vec2 operator-(const Vec2& a) { return {FT(-a.x), FT(-a.y)}; }
  friend Vec2 operator*(const FT& s, const Vec2& a) { return {FT(s * a.x), FT(s * a.y)}; }
  friend Vec2 operator*(const Vec2& a, const FT& s) { return {FT(s * a.x), FT(s * a.y)}; }
  friend Vec2 operator/(const Vec2& a, const FT& s) { return {FT(a.x / s), FT(a.y / s)}; }
  Vec2& operator+=(const Vec2& b) { x += b.x; y += b.y; return *this; }
  Vec2& operator-=(const Vec2& b) { x -= b.x; y -= b.y; return *this; }
  friend bool operator==(const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const Vec2& a, const Vec2& b) { return !(a == b); }
  /// Lexicographic order, for maps keyed by exact points.
  friend bool operator<(const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
};

template <class FT> FT dot(const Vec2<FT>& a, const Vec2<FT>& b) { return FT(a.x * b.x + a.y * b.y); }
template <class FT> FT cross(const Vec2<FT>& a, const Vec2<FT>& b) { return FT(a.x * b.y - a.y * b.x); }
/// Counter-clockwise perpendicular.
template <class FT> Vec2<FT> perp(const Vec2<FT>& a) { return {FT(-a.y), a.x}; }
template <class FT> FT l1_norm(const Vec2<FT>& a) {
  using std::abs;
  return FT(abs(a.x) + abs(a.y));
}

/// Value conversion between number types; exact into Rational, nearest into double.
template <class To, class From> To number_cast(const From& v) { return To(v); }
template <> inline double number_cast<double, Rational>(const Rational& v) { return nearest_double(v); }
template <> inline Rational number_cast<Rational, double>(const double& v) { return rational_from_double(v); }

template <class To, class From>
Vec2<To> convert(const Vec2<From>& p) { return {number_cast<To>(p.x), number_cast<To>(p.y)}; }

}  // namespace bguard
