// Filtered exact numbers for constructions that make many comparisons and
// keep few results (geogram's "filtered constructions", CGAL's lazy kernel):
// CGAL::Lazy_exact_nt over bguard's Rational computes every operation in
// double intervals and records it; a comparison the intervals decide costs no
// GMP operation, an undecided one (a tie, such as the exact zero levels of
// RBG App. A, rbg_appendix_placement.hpp) evaluates exactly just the
// expressions it depends on, and a result read with exact() evaluates just
// its own expression DAG. The same formulas therefore give the same exact
// numbers as with Rational, at the cost of intervals for everything that is
// only compared.
//
// LazyNumbers models rbg::PlacementNumbers (rbg_appendix_placement.hpp), the
// part of the Backend concept that the App. A placement uses; it is not a
// Backend (it constructs no curves).
#pragma once

#include <CGAL/Lazy_exact_nt.h>
#include <algorithm>
#include <cmath>
#include <CGAL/gmpxx.h>

#include "core/inline_rational.hpp"
#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

struct LazyNumbers {
  using FT = CGAL::Lazy_exact_nt<Rational>;
  static constexpr const char* name = "lazy";

  static int sign(const FT& a) { return int(CGAL::sign(a)); }
  /// One number compared with itself is equal without evaluating it.
  static int compare(const FT& a, const FT& b) { return CGAL::identical(a, b) ? 0 : int(CGAL::compare(a, b)); }
  static int sign_dot(const Vec2<FT>& u, const Vec2<FT>& v) { return sign(dot(u, v)); }
  static int sign_cross(const Vec2<FT>& u, const Vec2<FT>& v) { return sign(cross(u, v)); }
  static int orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
    return sign_cross(q - p, r - p);
  }
  /// The 1-norm of Sec. 3.7 (as both backends' norm()).
  static FT norm(const Vec2<FT>& v) { return FT(CGAL::abs(v.x) + CGAL::abs(v.y)); }

  static FT of(const Rational& q) { return FT(q); }
  static FT of(double d) { return FT(d); }  // exact: a double is a rational
  static FT of(const InlineRational& q) { return FT(q.rational()); }
  static Vec2<FT> of(const Vec2<InlineRational>& v) { return {of(v.x), of(v.y)}; }
  static Vec2<FT> of(const Vec2<Rational>& v) { return {of(v.x), of(v.y)}; }
  static Vec2<FT> of(const Vec2<double>& v) { return {of(v.x), of(v.y)}; }

  /// The exact value (evaluates the expression's DAG once, then cached).
  static Rational exact(const FT& a) { return a.exact(); }
  /// A double within 1e-12 (relative) of the exact value: the interval's
  /// midpoint when the interval is that tight, else the nearest double of
  /// the exact value (CGAL's to_double() settles for 1e-5, which moved App.
  /// A's second row by up to 1e-4 of the chord, a few % of its margin).
  /// Callers certify what they build from it.
  static double approx(const FT& a) {
    const auto& iv = a.approx();
    const double lo = iv.inf(), hi = iv.sup();
    if (hi - lo <= kRelativePrecision * std::max(std::fabs(lo), std::fabs(hi))) return lo + (hi - lo) / 2;
    return nearest_double(a.exact());
  }
  static constexpr double kRelativePrecision = 1e-12;
};

}  // namespace bguard
