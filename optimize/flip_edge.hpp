// Edge flip (BG 2020 Sec. 4.2, Fig. 13, App. C.2 step (3)): an interior
// edge that is not on a domain curve (curve edges are never flipped) is
// flipped when that lowers the squared deviation of the four vertices'
// valences from their optimum (6 inside the domain; on the boundary
// 1 + the interior angle / 60 degrees, clamped to [2, 6], which is 4 on a
// straight boundary). The four outer edges keep their control points, the
// new edge and the interiors are quasi-uniform; legal only if both new
// elements are certified regular with max E_conf below E_limit.
#pragma once

#include "optimize/element_nets.hpp"

namespace bguard::opt {

/// Flips edge e if legal (topology, certificate, E_limit); no valence test.
OpOutcome try_flip(HalfEdgeMesh& h, EH e, const OperatorContext& ctx);

/// The optimal valence of a vertex (App. C.2).
int optimal_valence(const HalfEdgeMesh& h, VH v);

/// App. C.2 step (3): every flippable edge whose flip reduces the valence deviation.
OperatorCounts flip_edges(HalfEdgeMesh& h, const OperatorContext& ctx);

}  // namespace bguard::opt
