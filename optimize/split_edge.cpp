#include "optimize/split_edge.hpp"

#include <deque>

namespace bguard::opt {

namespace {

/// Replaces edge k of a net (corner k -> k + 1) by given points and weights.
void set_edge(int n, FaceNet& f, int k, const EdgePoints& e) {
  const std::vector<std::size_t> lay = edge_layout(n, k);
  for (int s = 0; s <= n; ++s) {
    f.p[lay[std::size_t(s)]] = e.p[std::size_t(s)];
    if (!f.w.empty()) f.w[lay[std::size_t(s)]] = e.w[std::size_t(s)];
  }
}

EdgePoints reversed(EdgePoints e) {
  std::reverse(e.p.begin(), e.p.end());
  std::reverse(e.w.begin(), e.w.end());
  return e;
}

}  // namespace

OpOutcome try_split(HalfEdgeMesh& h, EH e, const OperatorContext& ctx) {
  const int n = h.n;
  const HH h0 = h.om.halfedge_handle(e, 0);
  const VH v = h.om.from_vertex_handle(h0), w = h.om.to_vertex_handle(h0);
  const EdgeData tag = h.ed(e);
  const bool on_curve = tag.curve >= 0;
  VertexData z;
  z.target = 0.5 * (h.vd(v).target + h.vd(w).target);
  EdgePoints half_vz, half_zw;  // curve edges: the exact restrictions, from v to z and z to w
  if (on_curve) {
    const Rational& tv = tag.t_from;
    const Rational& tw = tag.t_to;
    const Rational tm = (tv + tw) / 2;
    half_vz = curve_edge(h, tag.curve, tv, tm);
    half_zw = curve_edge(h, tag.curve, tm, tw);
    z.kind = VertexKind::on_curve;
    z.curve = tag.curve;
    z.t = tm;
  } else if (h.boundary(e)) {
    // A boundary edge away from the curves is on a side of the bbox rectangle.
    z.kind = VertexKind::on_side;
    z.axis = h.vd(v).p.y == h.vd(w).p.y ? 0 : 1;
  } else {
    z.kind = VertexKind::free;
  }

  // Bisect each adjacent face: listed from the edge's first corner (v', w', o),
  // the halves are (v', m, o) and (m, w', o), m the midpoint of v' w'.
  const Rational half(1, 2);
  const Bary A{1, 0, 0}, B{0, 1, 0}, C{0, 0, 1}, M{half, half, 0};
  struct Half {
    FaceNet net;
    int zcorner;  // which corner is z (its VH is set after the split)
  };
  std::vector<Half> halves;
  bool have_z = false;
  for (const HH he : {h0, h.om.opposite_halfedge_handle(h0)}) {
    const FH f = h.om.face_handle(he);
    if (!f.is_valid()) continue;
    const VH a = h.om.from_vertex_handle(he), b = h.om.to_vertex_handle(he);
    const VH o = h.om.to_vertex_handle(h.om.next_halfedge_handle(he));
    std::vector<Vec2<Rational>> p;
    std::vector<Rational> pw;
    h.net_from(f, a, p, pw);
    for (int s = 0; s < 2; ++s) {
      Half hf;
      const std::array<Bary, 3> d = s == 0 ? std::array<Bary, 3>{A, M, C} : std::array<Bary, 3>{M, B, C};
      sub_net(n, p, pw, d, hf.net.p, hf.net.w, h.doubles);
      hf.net.corner = s == 0 ? std::array<VH, 3>{a, VH(), o} : std::array<VH, 3>{VH(), b, o};
      hf.zcorner = s == 0 ? 1 : 0;
      if (on_curve) {
        // Edge 0 of each half lies on the split edge (a -> m, m -> b).
        const bool forward = a == v;
        const EdgePoints& first = forward ? half_vz : reversed(half_zw);
        const EdgePoints& second = forward ? half_zw : reversed(half_vz);
        set_edge(n, hf.net, 0, s == 0 ? first : second);
      }
      if (!have_z) {
        z.p = hf.net.p[bernstein_index(n, hf.zcorner == 1 ? 0 : n, hf.zcorner == 1 ? n : 0)];
        have_z = true;
      }
      halves.push_back(std::move(hf));
    }
  }
  std::vector<FaceNet> nets;
  for (const auto& hf : halves) nets.push_back(hf.net);
  const OpOutcome o = legal(nets, ctx, /*check_limit=*/false, n);
  if (o != OpOutcome::done) return o;

  const VH zh = h.om.add_vertex(OMesh::Point(z.p.x.get_d(), z.p.y.get_d(), 0));
  h.vd(zh) = z;
  h.om.split(e, zh);
  for (auto& hf : halves) hf.net.corner[std::size_t(hf.zcorner)] = zh;
  nets.clear();
  for (const auto& hf : halves) nets.push_back(hf.net);
  store_faces(h, nets);
  // Tags of the two halves (the old edge handle is one of them) and of the new edges.
  for (const HH he : h.om.voh_range(zh)) {
    const EH eh = h.om.edge_handle(he);
    EdgeData& d = h.ed(eh);
    const VH other = h.om.to_vertex_handle(he);
    d = EdgeData{};
    if (on_curve && (other == v || other == w)) {
      d.curve = tag.curve;
      const Rational& t_other = other == v ? tag.t_from : tag.t_to;
      const bool z_first = h.om.from_vertex_handle(h.om.halfedge_handle(eh, 0)) == zh;
      d.t_from = z_first ? z.t : t_other;
      d.t_to = z_first ? t_other : z.t;
    }
  }
  return OpOutcome::done;
}

OperatorCounts split_long_edges(HalfEdgeMesh& h, const OperatorContext& ctx) {
  OperatorCounts c;
  auto too_long = [&](EH e) {
    const HH h0 = h.om.halfedge_handle(e, 0);
    const double l = 0.5 * (h.vd(h.om.from_vertex_handle(h0)).target + h.vd(h.om.to_vertex_handle(h0)).target);
    return h.length(e) > 4.0 / 3.0 * l;
  };
  std::deque<EH> work;
  for (const EH e : h.om.edges())
    if (too_long(e)) work.push_back(e);
  while (!work.empty()) {
    const EH e = work.front();
    work.pop_front();
    if (h.om.status(e).deleted() || !too_long(e)) continue;
    const OpOutcome o = try_split(h, e, ctx);
    count(c, o);
    if (o != OpOutcome::done) continue;
    // The new vertex is the last one; its halves may still be long.
    const VH z{int(h.om.n_vertices()) - 1};
    for (const HH he : h.om.voh_range(z)) {
      const EH eh = h.om.edge_handle(he);
      if (too_long(eh)) work.push_back(eh);
    }
  }
  return c;
}

}  // namespace bguard::opt
