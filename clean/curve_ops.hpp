// Exact operations on one curve for the clean-up: the homogeneous form of a
// (cropped) curve, sub-curves, points, chords, moved end points, and bounds
// on how far a replacement is from the original (all exact rationals; a
// bound reported as a double is rounded up).
#pragma once

#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/rational_bezier.hpp"

namespace bguard::clean {

/// The curve restricted to [t_start, t_end], reparametrised to [0, 1], in
/// homogeneous form (unit weights for a polynomial curve).
HomogeneousCurve restricted(const InputCurve& c);

/// An uncropped curve with the same role, of the parametrised curve h: a
/// polynomial curve when all weights are equal, else weights scaled to w_0 = 1.
InputCurve make_curve(const HomogeneousCurve& h, std::string id, CurveRole role);

/// A straight segment a -> b (degree 1).
InputCurve make_line(const Vec2<Rational>& a, const Vec2<Rational>& b, std::string id, CurveRole role);

Vec2<Rational> point_at(const HomogeneousCurve& h, const Rational& t);
Vec2<Rational> first_point(const HomogeneousCurve& h);
Vec2<Rational> last_point(const HomogeneousCurve& h);

/// All control points equal: the curve is a point (its derivative vanishes
/// identically; positive weights).
bool is_point(const HomogeneousCurve& h);

/// Control points collinear and monotone along the chord (every control
/// vector has a non-negative dot product with the chord, chord not zero):
/// then the trace is exactly the segment between the end points (variation
/// diminishing: the projection on the chord is monotone).
bool is_straight_monotone(const HomogeneousCurve& h);

/// The same curve with its first (end = 0) or last (end = 1) control point
/// moved to p (weights kept). Every point moves by at most |p - old| (the
/// moved point's Bernstein weight is at most 1; positive weights).
HomogeneousCurve with_end_point(HomogeneousCurve h, int end, const Vec2<Rational>& p);

/// Squared distance from q to the segment a-b (exact).
Rational squared_distance_to_segment(const Vec2<Rational>& q, const Vec2<Rational>& a, const Vec2<Rational>& b);

/// Squared bound of the Hausdorff distance between h and its chord: the
/// largest squared distance of a control point from the chord segment (the
/// curve lies in the control hull, distance to a convex set is convex, and
/// every chord point has a curve point at its perpendicular distance).
Rational squared_chord_deviation(const HomogeneousCurve& h);

/// sqrt of a non-negative rational, rounded up to a double.
double sqrt_up(const Rational& squared);

/// Double homogeneous control points (x, y, w) for searches whose results
/// are confirmed exactly.
struct DoubleCurve {
  std::vector<double> x, y, w;
};
DoubleCurve to_double_curve(const HomogeneousCurve& h);
/// Point and derivative at t (homogeneous de Casteljau in double).
void eval_double(const DoubleCurve& c, double t, double* px, double* py, double* dx = nullptr, double* dy = nullptr);

/// The parameter s in [lo, hi] with the shortest rational: simplest_between
/// on the open interval, lo when lo == hi.
Rational short_parameter(const Rational& lo, const Rational& hi);

/// Largest side of the control points' bounding box.
Rational box_size(const HomogeneousCurve& h);

}  // namespace bguard::clean
