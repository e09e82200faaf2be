// Exact orientation and nesting of closed chains of polynomial and rational
// Bézier curves: the signed area (Green: the sum of the integrals of x dy)
// and winding numbers. One implementation for the mesher's closed-domain
// decision (backends/domain_sides.cpp) and the verifier's partition check
// (verify/partition.cpp): these are curve identities, neither depends on a
// construction or on the other's verdict.
//
// Rational curves (positive weights) lie in the convex hull of their
// control points, and their area is not rational in general: the sign of an
// area is decided by an enclosure that subdivision shrinks (area_sign()), a
// winding number by a polygon homotopic to the chain in the plane minus the
// point (winding_number()).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/bezier.hpp"
#include "core/rational.hpp"
#include "core/rational_bezier.hpp"

namespace bguard {

/// Exact integral of x dy along a polynomial Bézier curve on [0, 1].
Rational integral_x_dy(const std::vector<Vec2<Rational>>& poles);

/// Every weight > 0.
bool positive_weights(const std::vector<Rational>& w);

/// Positive weights c * rho^i: a Möbius reparametrisation of the polynomial
/// curve on the Euclidean control points (same trace, same direction), so
/// its integral_x_dy() is exact.
bool geometric_weights(const std::vector<Rational>& w);

/// Exact sign of `exact` + the integral of x dy along the rational `pieces`
/// (positive weights): the chords' integrals plus the enclosure of each
/// piece's deviation from its chord, bisecting the pieces with the largest
/// bounds until the enclosure excludes 0. +1 / -1 / 0 (then exactly 0: every
/// piece is straight), nullopt when more than `max_pieces` pieces would be needed.
std::optional<int> area_sign(const Rational& exact, std::vector<HomogeneousCurve> pieces, std::size_t max_pieces);

/// Exact winding number of the closed chain of rational curves (each in
/// traversal direction, positive weights) around q: each curve is replaced
/// by the control polygons of sub-curves whose control points' bounding box
/// excludes q (the sub-curve lies in it, so the polygon is homotopic to it
/// in the plane minus q). nullopt when q lies on the chain or a curve needs
/// more than `max_depth` bisections.
std::optional<int> winding_number(const Vec2<Rational>& q, const std::vector<HomogeneousCurve>& chain,
                                  int max_depth = 200);

}  // namespace bguard
