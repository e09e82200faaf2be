// Edge collapse (BG 2020 Sec. 4.2, Fig. 13, App. C.2 step (2)): the
// half-edge v -> w moves v onto w. Conformance rules of Sec. 4.2: curve end
// points (and branch points, bbox corners) are never collapsed; a vertex
// inside a domain curve only along an edge of that curve, which merges the
// two pieces c([t_u, t_v]) and c([t_v, t_w]) into the exact restriction
// c([t_u, t_w]) (Fig. 13 right); a vertex on a side of the bbox rectangle only
// along that side. Edges shared with unaffected triangles keep their control
// points; the other control points of the new elements are quasi-uniform.
// Legal only if every new element is certified regular and has max E_conf
// below E_limit (App. C.2 "Monotonicity").
#pragma once

#include "optimize/element_nets.hpp"

namespace bguard::opt {

/// Collapses half-edge he (its from-vertex onto its to-vertex) if legal.
OpOutcome try_collapse(HalfEdgeMesh& h, HH he, const OperatorContext& ctx);

/// App. C.2 step (2): every edge with l(v, w) < 4/5 * l(v, w)'s target, in
/// either direction, when no edge of the result would be longer than 4/3 of
/// its target (Botsch & Kobbelt 2004: a collapse must not create a long edge).
OperatorCounts collapse_short_edges(HalfEdgeMesh& h, const OperatorContext& ctx);

}  // namespace bguard::opt
