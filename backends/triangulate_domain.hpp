// Step (3) of BG Sec. 3.4: constrained triangulation of the straight-edge
// region left by the envelopes (holes), either inside a bounding rectangle or
// inside the closed domain (Remark "closed domain"), with CGAL's constrained
// Delaunay triangulation on exact predicates.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "backends/backend_concept.hpp"

namespace bguard {

struct DomainTriangulation {
  std::vector<std::array<std::size_t, 3>> faces;  ///< counter-clockwise corner point ids, inside the region
  std::string error;                              ///< empty on success
};

/// Triangulates the points with the given segments as constraints and keeps
/// the faces of odd nesting depth (crossing constraints from the unbounded
/// face): inside the rectangle / domain and outside every envelope.
/// Preconditions: points pairwise distinct; constraints do not cross. The
/// result fails (error set) if a constraint would need a construction (two
/// constraints cross) or a point lies on a constraint, splitting it.
template <Backend B>
DomainTriangulation triangulate_domain(const std::vector<Vec2<typename B::FT>>& points,
                                       const std::vector<std::pair<std::size_t, std::size_t>>& constraints);

}  // namespace bguard
