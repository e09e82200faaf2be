#include "optimize/flip_edge.hpp"

#include <algorithm>
#include <cmath>

namespace bguard::opt {

OpOutcome try_flip(HalfEdgeMesh& h, EH e, const OperatorContext& ctx) {
  if (h.boundary(e) || h.ed(e).curve >= 0 || !h.om.is_flip_ok(e)) return OpOutcome::refused_topology;
  const HH h0 = h.om.halfedge_handle(e, 0), h1 = h.om.opposite_halfedge_handle(h0);
  const VH v = h.om.from_vertex_handle(h0), w = h.om.to_vertex_handle(h0);
  const FH f0 = h.om.face_handle(h0), f1 = h.om.face_handle(h1);
  const VH x = h.om.to_vertex_handle(h.om.next_halfedge_handle(h0));  // f0 = (v, w, x)
  const VH y = h.om.to_vertex_handle(h.om.next_halfedge_handle(h1));  // f1 = (w, v, y)
  // The quad (v, y, w, x) counter-clockwise; new faces (v, y, x) and (y, w, x).
  auto outer = [&](FH f, VH a, VH b) {
    EdgePoints ep;
    h.edge_points(f, a, b, ep.p, ep.w);
    return ep;
  };
  const EdgePoints yx = straight_edge(h, y, x);
  EdgePoints xy = yx;
  std::reverse(xy.p.begin(), xy.p.end());
  std::reverse(xy.w.begin(), xy.w.end());
  std::vector<FaceNet> nets;
  nets.push_back(assemble_net(h, {v, y, x}, {outer(f1, v, y), yx, outer(f0, x, v)}));
  nets.push_back(assemble_net(h, {y, w, x}, {outer(f1, y, w), outer(f0, w, x), xy}));
  const OpOutcome o = legal(nets, ctx, /*check_limit=*/true, h.n);
  if (o != OpOutcome::done) return o;
  h.om.flip(e);
  h.ed(e) = EdgeData{};
  store_faces(h, nets);
  return OpOutcome::done;
}

int optimal_valence(const HalfEdgeMesh& h, VH v) {
  if (!h.om.is_boundary(v)) return 6;
  // Interior angle of the linear proxy at a boundary vertex.
  double angle = 0;
  for (const HH he : h.om.voh_range(v)) {
    if (!h.om.face_handle(he).is_valid()) continue;
    const HH prev = h.om.prev_halfedge_handle(he);
    const auto p = h.om.point(v);
    const auto a = h.om.point(h.om.to_vertex_handle(he)) - p;
    const auto b = h.om.point(h.om.from_vertex_handle(prev)) - p;
    angle += std::atan2(std::fabs(a[0] * b[1] - a[1] * b[0]), a[0] * b[0] + a[1] * b[1]);
  }
  const int opt = 1 + int(std::lround(angle / (M_PI / 3)));
  return std::clamp(opt, 2, 6);
}

OperatorCounts flip_edges(HalfEdgeMesh& h, const OperatorContext& ctx) {
  OperatorCounts c;
  const std::size_t ne = h.om.n_edges();
  for (std::size_t i = 0; i < ne; ++i) {
    const EH e{int(i)};
    if (h.om.status(e).deleted() || h.boundary(e) || h.ed(e).curve >= 0) continue;
    const HH h0 = h.om.halfedge_handle(e, 0), h1 = h.om.opposite_halfedge_handle(h0);
    const VH v = h.om.from_vertex_handle(h0), w = h.om.to_vertex_handle(h0);
    const VH x = h.om.to_vertex_handle(h.om.next_halfedge_handle(h0));
    const VH y = h.om.to_vertex_handle(h.om.next_halfedge_handle(h1));
    auto dev = [&](VH a, int delta) {
      const int d = int(h.om.valence(a)) + delta - optimal_valence(h, a);
      return d * d;
    };
    const int before = dev(v, 0) + dev(w, 0) + dev(x, 0) + dev(y, 0);
    const int after = dev(v, -1) + dev(w, -1) + dev(x, 1) + dev(y, 1);
    if (after >= before) continue;
    count(c, try_flip(h, e, ctx));
  }
  return c;
}

}  // namespace bguard::opt
