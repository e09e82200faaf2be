// Conformance of tagged edges to the input curves (issue 3, item 2).
//
// * Every curve_edges entry's control points (in edge direction) equal exactly
//   those of its input curve restricted to [t0, t1] (reversed when t0 > t1) and
//   degree-elevated to the mesh degree (BG 2020 Sec. 3.3: edges are the curve's
//   own sub-curves). For rational curves/meshes (RBG 2022, Lemma 1) the
//   homogeneous sub-curve is compared up to a Möbius reparametrisation: the
//   points must be equal and the weights w'_i = c * rho^i * w_i for constants
//   c, rho > 0.
// * Coverage: the intervals tagged on each curve cover [t_start, t_end] (the
//   curve's own parameter range) exactly k times almost everywhere, k = 1 for a
//   boundary-role curve in closed mode and k = 2 otherwise (two-sided curves).
#pragma once

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "verify/check_result.hpp"

namespace bguard::verify {

/// `mode` is the mesh's domain mode (closed or bbox). Codes: curve_index,
/// bad_interval, duplicate_tag, curve_degree, edge_not_on_curve, coverage.
CheckResult check_conformance(const Mesh<Rational>& mesh, const CurveSet& curves);

}  // namespace bguard::verify
