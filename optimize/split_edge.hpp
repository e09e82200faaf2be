// Edge split (BG 2020 Sec. 4.2, App. C.2 step (1)): an edge longer than
// 4/3 l(v, w) (linear proxy length) is split at its midpoint; each adjacent
// triangle is bisected (Bézier triangle bisection [Farin 1986],
// optimize/element_nets.hpp sub_net), so its two new maps are the old one
// composed with an affine domain map and are regular by construction. An
// edge on a domain curve c([t0, t1]) is split at t_m = (t0 + t1) / 2 into the
// exact restrictions c([t0, t_m]) and c([t_m, t1]): for polynomial meshes
// that is what bisection gives; for rational meshes (unit-end-weight form,
// docs/formats.md) and for float meshes (rounded numbers) the canonical pieces
// replace the bisected edge, so the new elements are certified like those of
// every other operator (the certificate, not the construction, decides).
// The new vertex gets l(z) = l(v, w).
#pragma once

#include "optimize/element_nets.hpp"

namespace bguard::opt {

/// Splits edge e if its new elements are certified regular.
OpOutcome try_split(HalfEdgeMesh& h, EH e, const OperatorContext& ctx);

/// App. C.2 step (1): every edge with l(v, w) > 4/3 * (l(v) + l(w)) / 2, new
/// halves included, until none is left.
OperatorCounts split_long_edges(HalfEdgeMesh& h, const OperatorContext& ctx);

}  // namespace bguard::opt
