// Conformance of tagged edges to the input curves (issue 3, item 2).
//
// * Every curve_edges entry's control points (in edge direction) equal exactly
//   those of its input curve restricted to [t0, t1] (reversed when t0 > t1) and
//   degree-elevated to the mesh degree (BG 2020 Sec. 3.3: edges are the curve's
//   own sub-curves). For rational curves/meshes (RBG 2022) an edge is accepted
//   when either
//   - (Möbius, RBG Lemma 1) the points are equal and the weights are
//     w'_i = c * rho^i * w_i for constants c, rho > 0; or
//   - (common factor) it is the same parametrised curve up to a common
//     positive polynomial factor: with E* = (E_x, E_y, E_w) the edge's
//     homogeneous Bernstein polynomials (mesh degree m) and C* the input
//     curve's homogeneous restriction (degree k <= m), E_x C_w - C_x E_w and
//     E_y C_w - C_y E_w vanish identically (exact Bernstein products), every
//     edge weight is positive and the end points are equal. This accepts the
//     unit-end-weight form (core/rational_bezier.hpp) bguard writes.
//   Both are exact identities; no tolerance.
// * Rounded mode (`ConformanceMode::rounded`, for meshes stored in doubles):
//   each control point must instead be the nearest double (ties to even) of
//   that exact one: the strongest statement a double mesh can satisfy in
//   general, since a restricted or elevated curve with double control points
//   rarely has double control points (BG Sec. 3.7). It is still an exact
//   check: one ulp off is rejected. Polynomial curves: the points of the
//   restricted, elevated curve, weights compared as in exact mode. Rational
//   curves (degree k with k + 1 <= m): the canonical piece is
//   elevate_to(unit_end_weight_form(restriction), m); its control points AND
//   weights must be their nearest doubles (rational curves of degree m keep
//   the polynomial rule). An edge that passes the exact-mode test is accepted
//   in rounded mode too.
// * Coverage: the intervals tagged on each curve cover [t_start, t_end] (the
//   curve's own parameter range) exactly k times almost everywhere, k = 1 for a
//   boundary-role curve in closed mode and k = 2 otherwise (two-sided curves).
#pragma once

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "verify/check_result.hpp"

namespace bguard::verify {

/// What "on the curve" means for a tagged edge: exactly the restricted input
/// curve, or its nearest doubles (see above).
enum class ConformanceMode { exact, rounded };
const char* to_string(ConformanceMode m);

/// `mode` is the mesh's domain mode (closed or bbox). Codes: curve_index,
/// bad_interval, duplicate_tag, curve_degree, edge_not_on_curve, coverage.
/// `on_curves_exactly` (optional): whether the check passed with every edge
/// exactly on its curve, i.e. it would pass in exact mode too (rounded mode:
/// every accepted edge equals its unrounded canonical piece, or passes an
/// exact-mode test).
CheckResult check_conformance(const Mesh<Rational>& mesh, const CurveSet& curves,
                              ConformanceMode mode = ConformanceMode::exact, bool* on_curves_exactly = nullptr);

}  // namespace bguard::verify
