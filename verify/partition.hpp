// Partition (issue 3, item 4): the mesh covers the domain exactly once.
//
// Certificate (degree theory): if every element is regular (det J > 0 on the
// closed triangle), every interior edge is shared by exactly two triangles in
// opposite directions with identical control points (continuity), and the
// mesh boundary, as an oriented cycle, is exactly the positively oriented
// domain boundary, then every point of the domain not on an edge has exactly
// one preimage and every point outside none: for such y the number of
// preimages equals the winding number of the boundary cycle around y. This
// module checks the combinatorial and boundary parts; regularity and
// continuity are separate checks, and certified() needs all of them.
//  * edge-manifold, consistent orientation, no degenerate triangles, at most one
//    boundary fan per vertex;
//  * closed mode: boundary edges are exactly the tagged edges of boundary-role
//    curves (their coverage is counted by the conformance check); each boundary
//    loop is oriented counter-clockwise iff its nesting depth is even (outer
//    loops CCW, holes CW), decided by the exact sign of the loop's area and
//    exact winding numbers (bbox subdivision of the loops; rational edges by
//    rational de Casteljau on homogeneous points, positive weights: convex
//    hull property). Polynomial pieces (and rational ones with Möbius weights
//    c rho^i) have exact rational areas; a genuinely rational piece's area is
//    enclosed exactly: the integral of x dy along its chord plus a rational
//    bound on the area between the piece and its chord (partition.cpp,
//    area_piece), its pieces bisected until the enclosure of the loop's area
//    excludes 0 (undecided, code loop_orientation_undecided, only when a
//    subdivision budget runs out with several loops: one loop's orientation
//    is forced by the positive elements);
//  * bbox mode: boundary edges lie on the rectangle's sides, run
//    counter-clockwise and tile each side exactly once;
//  * every interior vertex is wrapped exactly once (the corner sectors of its
//    incident triangles, each < pi when the corners are regular, contain a fixed
//    direction exactly once in total; exact cross products);
//  * polynomial meshes: the exact element areas (the integral of det J, computed
//    as the boundary integral of x dy, BG Sec. 3 / Green) sum to the exact
//    domain area: the rectangle, or sum over boundary loops of (-1)^depth |area|
//    with loop areas from the input curves' Bernstein integrals (an interior
//    edge whose two sides are the same curve adds exactly opposite integrals
//    and is left out of the sum, which is exact either way). Rational
//    elements have no rational area, so this cross-check is not applicable
//    there (the certificate above does not need it).
//  * rounded conformance mode (meshes in doubles, see conformance.hpp): the
//    domain is the one bounded by the rounded curve pieces, so the loop areas
//    (orientation and area cross-check) are the exact integrals over the
//    mesh's own boundary edges rather than over the input curves.
#pragma once

#include "core/loop_area.hpp"

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "verify/check_result.hpp"
#include "verify/conformance.hpp"

namespace bguard::verify {

struct PartitionFigures {
  Rational element_area_sum;  ///< polynomial meshes
  Rational domain_area;
  bool area_available = false;
  std::size_t boundary_loops = 0;
  std::size_t interior_vertices = 0;
};

/// Codes: degenerate_triangle, non_manifold_edge, inconsistent_orientation,
/// non_manifold_vertex, boundary_not_on_domain, boundary_curve_inside,
/// boundary_coverage, boundary_direction, loop_orientation, vertex_winding,
/// area_mismatch; undecided: loop_nesting, loop_orientation_undecided.
CheckResult check_partition(const Mesh<Rational>& mesh, const CurveSet& curves, PartitionFigures* figures = nullptr,
                            ConformanceMode mode = ConformanceMode::exact);

/// Exact integral of x dy along a polynomial Bézier curve on [0, 1] (core/loop_area.hpp).
using bguard::integral_x_dy;

}  // namespace bguard::verify
