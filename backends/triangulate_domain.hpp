// Step (3) of BG Sec. 3.4: constrained triangulation of the straight-edge
// region left by the envelopes (holes), either inside a bounding rectangle or
// inside the closed domain (Remark "closed domain"), with CGAL's constrained
// Delaunay triangulation on exact predicates.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/rational.hpp"

#include "backends/backend_concept.hpp"

namespace bguard {

/// Delaunay refinement of the straight region (issue 12, `--step3 cdt`):
/// Ruppert's algorithm on the constrained Delaunay triangulation, with the
/// guard edges protected. BG Sec. 3.4 step (3) allows any triangulation of
/// the region that keeps the guarding triangles' edges; step (4) builds each
/// curved element on its guarding triangle, so a point on a guard edge would
/// be a hanging vertex on a curved element's straight side. Hence a
/// triangle whose circumcentre encroaches a guard edge (lies in its closed
/// diametral disk) or lies behind one (the segment from the triangle's
/// centroid to it meets a guard edge) is refused and kept as it is; a
/// bounding-rectangle side in that position is split at a point between its
/// ends instead (Ruppert's rule: the rectangle stays the same rectangle,
/// tiled by more edges, which the partition check accepts).
/// A closed axis-parallel box, exactly: lower-left and upper-right corners.
using ExactBox = std::array<Vec2<Rational>, 2>;
/// The bounding box of a triangle's corners.
ExactBox exact_box(const Vec2<Rational>& a, const Vec2<Rational>& b, const Vec2<Rational>& c);
/// True iff two closed boxes share a point.
bool boxes_meet(const ExactBox& p, const ExactBox& q);

struct Step3Refinement {
  Rational min_sin2 = 0;   ///< bad: sin^2 of the smallest angle < min_sin2 (decided exactly); 0: no angle criterion
  Rational max_edge2 = 0;  ///< bad: an edge's squared length > max_edge2 (exactly); 0: no size criterion
  std::size_t guard_constraints = 0;  ///< the first constraints are guard edges, never split; the rest (the rectangle) may be
  std::size_t max_points = 4'000'000;  ///< refinement fails when it would insert more points
  bool short_points = true;  ///< exact backend: a short dyadic point near each circumcentre (issue 10), else the circumcentre
  /// Where the criteria apply: a triangle is bad only if its bounding box
  /// meets one of these closed boxes (lower-left, upper-right corners);
  /// empty: everywhere. The float backend's step-5 retry (issue 11) refines
  /// only around the straight triangles whose rounded nets failed, so the
  /// rest of the mesh stays the plain triangulation.
  std::vector<ExactBox> regions;
};

/// What the refinement did (step 3's counters).
struct RefinementCounts {
  std::size_t steiner_points = 0;    ///< circumcentres (or points near them) inserted
  std::size_t rectangle_splits = 0;  ///< points inserted on the bounding rectangle's sides
  std::size_t refused_guard = 0;     ///< bad triangles kept: the circumcentre encroaches or lies behind a guard edge
  std::size_t refused_rounding = 0;  ///< float: bad triangles kept because the circumcentre's nearest double is not a valid point
  std::size_t refused_unreached = 0; ///< bad triangles kept: the circumcentre outside the triangle's conflict region without a constraint between (never expected)
  std::size_t bad_left = 0;          ///< bad triangles in the result (the refused ones that survived)
};

struct DomainTriangulation {
  std::vector<std::array<std::size_t, 3>> faces;  ///< counter-clockwise corner point ids, inside the region
  std::string error;                              ///< empty on success
  RefinementCounts refinement;                    ///< refine_domain only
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

/// triangulate_domain() followed by Delaunay refinement (Step3Refinement):
/// the inserted points are appended to `points` (pairwise distinct, doubles
/// for the float backend, exact rationals for the exact one); the faces refer
/// to them by index. The first `guard_constraints` constraints are edges of
/// the result; the rectangle's sides may be tiled by several edges.
template <Backend B>
DomainTriangulation refine_domain(std::vector<Vec2<typename B::FT>>& points,
                                  const std::vector<std::pair<std::size_t, std::size_t>>& constraints,
                                  const Step3Refinement& criteria);

/// The refinement's criteria, exactly: is (a, b, c) bad? (Also used by the
/// tests to check the result.)
bool refinement_bad_shape(const Vec2<Rational>& a, const Vec2<Rational>& b, const Vec2<Rational>& c,
                          const Step3Refinement& criteria);
/// The circumcentre of a non-degenerate triangle, exactly.
Vec2<Rational> exact_circumcenter(const Vec2<Rational>& a, const Vec2<Rational>& b, const Vec2<Rational>& c);
/// True iff the closed segments [g, c] and [p, q] meet (exact).
bool segments_meet(const Vec2<Rational>& g, const Vec2<Rational>& c, const Vec2<Rational>& p, const Vec2<Rational>& q);
/// True iff c lies in the closed disk with diameter [p, q] (Ruppert's encroachment, exact).
bool encroaches(const Vec2<Rational>& c, const Vec2<Rational>& p, const Vec2<Rational>& q);

}  // namespace bguard
