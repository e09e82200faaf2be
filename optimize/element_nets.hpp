// Control nets of the elements a combinatorial operator creates (BG 2020
// Sec. 4.2, Fig. 13), and the legality test every operator applies to them.
//  * split: Bézier triangle bisection [Farin 1986], as the blossom of the old
//    (homogeneous, for rational meshes) net at the sub-triangle's corners:
//    each new map is the old one composed with an affine domain map, so it is
//    regular when the old one was;
//  * collapse and flip: control points shared with unaffected triangles are
//    kept (C0), edges on a domain curve are the exact restriction of the
//    curve to the edge's interval, and every other control point is the
//    quasi-uniform p_ijk = (i a + j b + k c) / n (weight 1);
//  * float meshes: every constructed number rounded to the nearest double
//    (as the float backend writes them), before certification.
// Legality (Sec. 4.2, App. C.2 "Monotonicity"): every new element certified
// regular by the conservative det J bound (optimize/certify.hpp, the shared
// bguard_jacobian library) and, for collapses and flips, max E_conf of every
// new element below E_limit.
#pragma once

#include <array>
#include <vector>

#include "optimize/certify.hpp"
#include "optimize/conformal_energy.hpp"
#include "optimize/half_edge_mesh.hpp"

namespace bguard::opt {

/// A barycentric point of the reference triangle (exact).
using Bary = std::array<Rational, 3>;

/// The net of the sub-triangle with domain corners d0, d1, d2 of the net
/// (p, w) (w empty: polynomial): control point (i, j, k) is the blossom
/// b(d0^i, d1^j, d2^k), evaluated on homogeneous points for rational nets.
/// `to_doubles`: every output number rounded to the nearest double (float
/// meshes, as HalfEdgeMesh::round_if).
void sub_net(int n, const std::vector<Vec2<Rational>>& p, const std::vector<Rational>& w, const std::array<Bary, 3>& d,
             std::vector<Vec2<Rational>>& out_p, std::vector<Rational>& out_w, bool to_doubles = false);

/// Edge control points (from one end to the other) and weights.
struct EdgePoints {
  std::vector<Vec2<Rational>> p;
  std::vector<Rational> w;  ///< empty for polynomial meshes
};

/// The exact restriction c([t0, t1]) of curve `curve` at the mesh degree
/// (optimize/curve_pieces.hpp canonical form), rounded for float meshes.
EdgePoints curve_edge(const HalfEdgeMesh& h, int curve, const Rational& t0, const Rational& t1);

/// The straight edge from vertex a to vertex b with uniformly spaced control
/// points, rounded for float meshes. Rational meshes: the end weights are the
/// vertices' corner weights (corner_weight), the inner ones 1; the image is
/// the segment whatever the (positive) weights.
EdgePoints straight_edge(const HalfEdgeMesh& h, VH a, VH b);

/// The weight of vertex v as a corner of its elements (1 for polynomial
/// meshes). A split vertex inside an element gets the parent's homogeneous
/// weight at the midpoint, not 1, and C0 (shared edges with equal weights)
/// makes it the same in every element at v; new edges must end with it.
Rational corner_weight(const HalfEdgeMesh& h, VH v);

/// The net of a new element with corners a, b, c (counter-clockwise) from
/// its three edges (edge k from corner k to corner k + 1) and the
/// quasi-uniform interior, rounded for float meshes.
FaceNet assemble_net(const HalfEdgeMesh& h, const std::array<VH, 3>& corner, const std::array<EdgePoints, 3>& edge);

/// Max E_conf of a net at the objective's sample points (doubles; BG App.
/// C.2's max_t E_conf). Infinity where det J is not positive at a sample.
double net_max_econf(const BasisTable& basis, const FaceNet& f);

/// Per-operator counts (stats: done / refused as irregular / refused by E_limit
/// or another rule).
struct OperatorCounts {
  std::size_t done = 0, refused_irregular = 0, refused_limit = 0, refused_topology = 0;
  OperatorCounts& operator+=(const OperatorCounts& o) {
    done += o.done, refused_irregular += o.refused_irregular, refused_limit += o.refused_limit,
        refused_topology += o.refused_topology;
    return *this;
  }
};

enum class OpOutcome { done, refused_irregular, refused_limit, refused_topology, not_wanted };
void count(OperatorCounts& c, OpOutcome o);

/// Shared inputs of the operators.
struct OperatorContext {
  const BasisTable* basis = nullptr;
  double e_limit = 0;  ///< App. C.2: collapses and flips keep max E_conf of new elements below it
  CertifyStats* certify = nullptr;
};

/// Legality of a set of new elements: certified regular (all), E_conf
/// finite in doubles at every sample point (all; else refused_limit), and
/// (`check_limit`: collapse, flip) max E_conf < E_limit.
OpOutcome legal(const std::vector<FaceNet>& faces, const OperatorContext& ctx, bool check_limit, int n);

/// Writes proposed faces into the mesh after the connectivity change: each
/// FaceNet's face is found by its corners.
void store_faces(HalfEdgeMesh& h, const std::vector<FaceNet>& faces);

}  // namespace bguard::opt
