// C0 continuity (issue 3, item 3): triangles sharing an edge (same two vertex
// ids) have identical edge control points, in opposite directions, and
// identical weights; every triangle's corner control points are its vertices.
#pragma once

#include "core/mesh.hpp"
#include "verify/check_result.hpp"

namespace bguard::verify {

/// Codes: corner_mismatch, edge_mismatch, weight_mismatch.
CheckResult check_continuity(const Mesh<Rational>& mesh);

}  // namespace bguard::verify
