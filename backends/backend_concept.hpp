// The backend concept: everything the Bézier Guarding steps need from a number
// system, in one documented traits interface (after CGAL's Kernel concept).
// The steps in backends/ are templates over a Backend; exact vs. inexact is a
// type swap (ExactBackend / FloatBackend), never a copy of the code, and both
// live in one binary so that they can be compared in one run.
//
// A model B provides:
//   typename B::FT                 the number type of constructed coordinates
//   static constexpr const char* name
//   static FT from_rational(const Rational&)   input conversion (nearest double, ties to even)
//   static Rational to_rational(const FT&)     exact value of an FT
//   static bool is_finite(const FT&)
//   static FT norm(const Vec2<FT>&)            the norm of Sec. 3.7 (1-norm: rational)
//   static FT between(const FT& a, const FT& b)   some number strictly inside (a, b), a < b
//   static std::pair<double,double> to_interval(const FT&)   an enclosing double interval
//   static bool resolves(double height, double magnitude)   can envelopes of that height,
//                                  among coordinates of that size, still be separated
//                                  by bisection (always for exact constructions)
// the one construction that relates FT to the exact input, the sub-curves of
// Sec. 3.2 (each piece is the input curve restricted to its interval):
//   typename B::CurveCompanion     what the backend keeps beside a piece's FT
//                                  control points to construct its halves
//   static Poly<FT> curve_points(const Poly<Rational>& exact, CurveCompanion& out)
//                                  the FT control points of an exact curve
//   static std::pair<Poly<FT>, Poly<FT>> bisect_curve(const Poly<FT>& c,
//       const CurveCompanion& cc, CurveCompanion& left, CurveCompanion& right)
//                                  the halves at t = 1/2 of the curve (c, cc)
// The exact backend bisects exactly (an empty companion); the float backend
// returns the correctly rounded exact halves, so a piece's control points are
// within half an ulp of the input curve's restriction at any depth;
// and exact predicates (sign of the exact value for the FT inputs, never of a
// rounded one), each counted in predicate_stats():
//   static int sign_cross(const Vec2<FT>& u, const Vec2<FT>& v)    sign of u x v
//   static int sign_dot(const Vec2<FT>& u, const Vec2<FT>& v)      sign of u . v
//   static int orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r)
//                                                  sign of (q-p) x (r-p), +1 = ccw
//   static int compare(const FT& a, const FT& b)   -1, 0, +1
#pragma once

#include <concepts>
#include <utility>

#include "core/bezier.hpp"
#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

template <class B>
concept Backend = requires(const typename B::FT& a, const Vec2<typename B::FT>& u, const Rational& q,
                           const Poly<Rational>& exact, const Poly<typename B::FT>& c,
                           typename B::CurveCompanion& cc) {
  typename B::FT;
  { B::name } -> std::convertible_to<const char*>;
  { B::from_rational(q) } -> std::same_as<typename B::FT>;
  { B::to_rational(a) } -> std::same_as<Rational>;
  { B::is_finite(a) } -> std::same_as<bool>;
  { B::norm(u) } -> std::same_as<typename B::FT>;
  { B::between(a, a) } -> std::same_as<typename B::FT>;
  { B::to_interval(a) } -> std::same_as<std::pair<double, double>>;
  { B::sign_cross(u, u) } -> std::same_as<int>;
  { B::sign_dot(u, u) } -> std::same_as<int>;
  { B::orientation(u, u, u) } -> std::same_as<int>;
  { B::compare(a, a) } -> std::same_as<int>;
  { B::resolves(0.0, 0.0) } -> std::same_as<bool>;
  { B::curve_points(exact, cc) } -> std::same_as<Poly<typename B::FT>>;
  { B::bisect_curve(c, cc, cc, cc) } -> std::same_as<std::pair<Poly<typename B::FT>, Poly<typename B::FT>>>;
};

}  // namespace bguard
