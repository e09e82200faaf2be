#include "optimize/collapse_edge.hpp"

#include <map>

namespace bguard::opt {

namespace {

/// A curve edge seen from a vertex pair: the curve and the parameters at both ends.
struct PairTag {
  int curve = -1;
  Rational t_x, t_w;  // at the outer vertex x and at the centre vertex
};

bool constrained(const HalfEdgeMesh& h, EH e) { return h.ed(e).curve >= 0 || h.boundary(e); }

/// Edge points x -> y of the existing edge, read from one of its faces.
EdgePoints existing_edge(const HalfEdgeMesh& h, VH x, VH y) {
  HH he = h.om.find_halfedge(x, y);
  EdgePoints e;
  FH f = h.om.face_handle(he);
  if (!f.is_valid()) f = h.om.face_handle(h.om.opposite_halfedge_handle(he));
  h.edge_points(f, x, y, e.p, e.w);
  return e;
}

EdgePoints reversed(EdgePoints e) {
  std::reverse(e.p.begin(), e.p.end());
  std::reverse(e.w.begin(), e.w.end());
  return e;
}

}  // namespace

OpOutcome try_collapse(HalfEdgeMesh& h, HH he, const OperatorContext& ctx) {
  const VH v = h.om.from_vertex_handle(he), w = h.om.to_vertex_handle(he);
  const EH e = h.om.edge_handle(he);
  const VertexData& dv = h.vd(v);
  // Sec. 4.2's conformance rules.
  switch (dv.kind) {
    case VertexKind::fixed: return OpOutcome::refused_topology;
    case VertexKind::on_curve:
      if (h.ed(e).curve != dv.curve) return OpOutcome::refused_topology;
      break;
    case VertexKind::on_side:
      if (!h.boundary(e) || h.ed(e).curve >= 0) return OpOutcome::refused_topology;
      break;
    case VertexKind::free:
      if (h.om.is_boundary(v) || h.ed(e).curve >= 0) return OpOutcome::refused_topology;
      break;
  }
  if (!h.om.is_collapse_ok(he)) return OpOutcome::refused_topology;
  // The wing edges (x, v) of the removed triangles merge into (x, w): they
  // must carry no constraint (a curve or boundary edge would vanish).
  for (const HH s : {he, h.om.opposite_halfedge_handle(he)}) {
    if (!h.om.face_handle(s).is_valid()) continue;
    const HH nx = h.om.next_halfedge_handle(s);
    const VH x = h.om.to_vertex_handle(nx);
    if (constrained(h, h.om.edge_handle(h.om.find_halfedge(x, v)))) return OpOutcome::refused_topology;
  }

  // The merged curve edge (u, v) + (v, w) -> (u, w).
  PairTag merged;
  VH u;
  if (dv.kind == VertexKind::on_curve) {
    for (const HH s : h.om.voh_range(v)) {
      const EH es = h.om.edge_handle(s);
      if (es != e && h.ed(es).curve == dv.curve) {
        u = h.om.to_vertex_handle(s);
        merged.curve = dv.curve;
        merged.t_x = h.edge_t(es, u);
        merged.t_w = h.edge_t(e, w);
      }
    }
  }

  // New elements: every face of v not on edge e, with v replaced by w.
  std::vector<FaceNet> nets;
  for (const FH f : h.om.vf_range(v)) {
    bool on_e = false;
    for (const VH c : h.om.fv_range(f)) on_e |= c == w;
    if (on_e) continue;
    std::vector<Vec2<Rational>> p;
    std::vector<Rational> pw;
    const auto c0 = h.corners(f);
    const int r = c0[0] == v ? 0 : c0[1] == v ? 1 : 2;
    const VH x = c0[std::size_t((r + 1) % 3)], y = c0[std::size_t((r + 2) % 3)];
    auto spoke = [&](VH a) -> EdgePoints {  // w -> a
      if (a == u && merged.curve >= 0) return curve_edge(h, merged.curve, merged.t_w, merged.t_x);
      if (h.om.find_halfedge(w, a).is_valid()) return existing_edge(h, w, a);
      return straight_edge(h, w, a);
    };
    std::array<EdgePoints, 3> edges;
    edges[0] = spoke(x);
    edges[1] = existing_edge(h, x, y);
    edges[2] = reversed(spoke(y));
    nets.push_back(assemble_net(h, {w, x, y}, edges));
  }
  const OpOutcome o = legal(nets, ctx, /*check_limit=*/true, h.n);
  if (o != OpOutcome::done) return o;

  // Tags after the collapse, by the outer vertex of each edge at w.
  std::map<int, PairTag> tags;
  for (const HH s : h.om.voh_range(w)) {
    const EH es = h.om.edge_handle(s);
    const VH x = h.om.to_vertex_handle(s);
    if (x == v || h.ed(es).curve < 0) continue;
    tags[x.idx()] = PairTag{h.ed(es).curve, h.edge_t(es, x), h.edge_t(es, w)};
  }
  if (merged.curve >= 0) tags[u.idx()] = merged;
  h.om.collapse(he);
  for (const HH s : h.om.voh_range(w)) {
    const EH es = h.om.edge_handle(s);
    const VH x = h.om.to_vertex_handle(s);
    EdgeData d;
    if (auto it = tags.find(x.idx()); it != tags.end()) {
      d.curve = it->second.curve;
      const bool w_first = h.om.from_vertex_handle(h.om.halfedge_handle(es, 0)) == w;
      d.t_from = w_first ? it->second.t_w : it->second.t_x;
      d.t_to = w_first ? it->second.t_x : it->second.t_w;
    }
    h.ed(es) = d;
  }
  store_faces(h, nets);
  return OpOutcome::done;
}

OperatorCounts collapse_short_edges(HalfEdgeMesh& h, const OperatorContext& ctx) {
  OperatorCounts c;
  auto target = [&](VH a, VH b) { return 0.5 * (h.vd(a).target + h.vd(b).target); };
  // Botsch & Kobbelt: no edge of the result longer than 4/3 of its target.
  auto creates_long_edge = [&](VH v, VH w) {
    const auto pw = h.om.point(w);
    for (const VH x : h.om.vv_range(v))
      if (x != w && (h.om.point(x) - pw).norm() > 4.0 / 3.0 * target(x, w)) return true;
    return false;
  };
  const std::size_t ne = h.om.n_edges();
  for (std::size_t i = 0; i < ne; ++i) {
    const EH e{int(i)};
    if (h.om.status(e).deleted()) continue;
    const HH h0 = h.om.halfedge_handle(e, 0);
    const VH a = h.om.from_vertex_handle(h0), b = h.om.to_vertex_handle(h0);
    if (!(h.length(e) < 4.0 / 5.0 * target(a, b))) continue;
    OpOutcome o = OpOutcome::refused_topology;
    bool tried = false;
    for (const HH he : {h0, h.om.opposite_halfedge_handle(h0)}) {
      const VH v = h.om.from_vertex_handle(he), w = h.om.to_vertex_handle(he);
      if (h.vd(v).kind == VertexKind::fixed || creates_long_edge(v, w)) continue;
      tried = true;
      o = try_collapse(h, he, ctx);
      if (o == OpOutcome::done) break;
    }
    if (tried) count(c, o);
  }
  return c;
}

}  // namespace bguard::opt
