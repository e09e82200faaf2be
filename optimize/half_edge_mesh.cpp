#include "optimize/half_edge_mesh.hpp"

#include <cmath>

namespace bguard::opt {

const Rational& HalfEdgeMesh::edge_t(EH e, VH v) const {
  const HH h0 = om.halfedge_handle(e, 0);
  return om.from_vertex_handle(h0) == v ? ed(e).t_from : ed(e).t_to;
}

std::array<VH, 3> HalfEdgeMesh::corners(FH f) const {
  const VH a = fd(f).anchor;
  HH h = om.halfedge_handle(f);
  while (om.from_vertex_handle(h) != a) h = om.next_halfedge_handle(h);
  const VH b = om.to_vertex_handle(h);
  const VH c = om.to_vertex_handle(om.next_halfedge_handle(h));
  return {a, b, c};
}

std::vector<std::size_t> rotation_map(int n) {
  std::vector<std::size_t> map(triangle_point_count(n));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) map[bernstein_index(n, j, n - i - j)] = bernstein_index(n, i, j);
  return map;
}

void HalfEdgeMesh::net_from(FH f, VH start, std::vector<Vec2<Rational>>& p, std::vector<Rational>& w) const {
  const auto c = corners(f);
  const FaceData& d = fd(f);
  p = d.p;
  w = d.w;
  const int r = c[0] == start ? 0 : c[1] == start ? 1 : 2;
  if (r == 0) return;
  const std::vector<std::size_t> map = rotation_map(n);
  for (int k = 0; k < r; ++k) {
    std::vector<Vec2<Rational>> q(p.size());
    std::vector<Rational> qw(w.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      q[i] = p[map[i]];
      if (!w.empty()) qw[i] = w[map[i]];
    }
    p.swap(q), w.swap(qw);
  }
}

void HalfEdgeMesh::edge_points(FH f, VH from, VH to, std::vector<Vec2<Rational>>& p, std::vector<Rational>& w) const {
  std::vector<Vec2<Rational>> net;
  std::vector<Rational> nw;
  net_from(f, from, net, nw);
  const auto c = corners(f);
  const VH second = c[0] == from ? c[1] : c[1] == from ? c[2] : c[0];
  // Corner 0 -> corner 1 is edge 0; corner 0 -> corner 2 is edge 2 (c -> a) reversed.
  const std::vector<std::size_t> lay = edge_layout(n, second == to ? 0 : 2);
  p.assign(std::size_t(n + 1), {});
  w.assign(rational ? std::size_t(n + 1) : 0, Rational(1));
  for (int s = 0; s <= n; ++s) {
    const std::size_t src = lay[std::size_t(second == to ? s : n - s)];
    p[std::size_t(s)] = net[src];
    if (rational) w[std::size_t(s)] = nw[src];
  }
}

Rational HalfEdgeMesh::round_if(const Rational& q) const {
  // core's short_dyadic first: the split's sub-nets keep many old control
  // points, and nearest_double and the way back cost ~3,600 instructions per
  // number (5 % of all at C100, callgrind) where the test costs a few.
  if (!doubles || short_dyadic(q)) return q;
  const double d = nearest_double(q);
  return std::isfinite(d) ? rational_from_double(d) : q;
}

double HalfEdgeMesh::length(EH e) const {
  const HH h = om.halfedge_handle(e, 0);
  return (om.point(om.to_vertex_handle(h)) - om.point(om.from_vertex_handle(h))).norm();
}

HalfEdgeMesh build_half_edge_mesh(const MeshModel& model, const Mesh<Rational>& mesh, const std::vector<double>& targets) {
  HalfEdgeMesh h;
  h.om.request_vertex_status();
  h.om.request_edge_status();
  h.om.request_halfedge_status();
  h.om.request_face_status();
  h.om.add_property(h.vprop);
  h.om.add_property(h.eprop);
  h.om.add_property(h.fprop);
  h.n = mesh.degree;
  h.rational = !mesh.weights.empty();
  h.doubles = model.doubles();
  h.curves = &model.curves();
  h.header.degree = mesh.degree;
  h.header.domain = mesh.domain;
  h.header.rectangle = mesh.rectangle;

  std::vector<VH> vh;
  vh.reserve(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const VertexVar& x = model.vertices()[v];
    const VH handle = h.om.add_vertex(OMesh::Point(x.pd.x, x.pd.y, 0));
    VertexData& d = h.vd(handle);
    d.p = x.p;
    d.kind = x.kind;
    d.curve = x.curve;
    d.t = x.t;
    d.axis = x.axis;
    d.target = v < targets.size() ? targets[v] : 0;
    vh.push_back(handle);
  }
  const std::size_t per = mesh.points_per_triangle();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& T = mesh.triangles[t];
    const FH f = h.om.add_face(vh[std::size_t(T[0])], vh[std::size_t(T[1])], vh[std::size_t(T[2])]);
    if (!f.is_valid())
      throw ModelError("triangle " + std::to_string(t) +
                       ": the mesh is not a 2-manifold at one of its corners (regions touching at a vertex); "
                       "the combinatorial optimisation (OpenMesh half-edges) cannot represent it");
    FaceData& d = h.fd(f);
    d.anchor = vh[std::size_t(T[0])];
    d.p.assign(mesh.control_points.begin() + std::ptrdiff_t(t * per), mesh.control_points.begin() + std::ptrdiff_t((t + 1) * per));
    if (h.rational) d.w.assign(mesh.weights.begin() + std::ptrdiff_t(t * per), mesh.weights.begin() + std::ptrdiff_t((t + 1) * per));
  }
  for (const EdgeVar& e : model.edges()) {
    if (e.kind != EdgeKind::curve) continue;
    const HH he = h.om.find_halfedge(vh[std::size_t(e.a)], vh[std::size_t(e.b)]);
    const EH eh = h.om.edge_handle(he);
    EdgeData& d = h.ed(eh);
    d.curve = e.curve;
    const bool same = h.om.from_vertex_handle(h.om.halfedge_handle(eh, 0)) == vh[std::size_t(e.a)];
    d.t_from = same ? e.ta : e.tb;
    d.t_to = same ? e.tb : e.ta;
  }
  return h;
}

Mesh<Rational> to_mesh(const HalfEdgeMesh& h, std::vector<double>* targets) {
  Mesh<Rational> m = h.header;
  std::vector<std::int64_t> id(h.om.n_vertices(), -1);
  for (const VH v : h.om.vertices()) {
    if (h.om.is_isolated(v)) continue;
    id[std::size_t(v.idx())] = std::int64_t(m.vertices.size());
    m.vertices.push_back(h.vd(v).p);
    if (targets) targets->push_back(h.vd(v).target);
  }
  for (const FH f : h.om.faces()) {
    const auto c = h.corners(f);
    const std::int64_t t = std::int64_t(m.triangles.size());
    m.triangles.push_back({id[std::size_t(c[0].idx())], id[std::size_t(c[1].idx())], id[std::size_t(c[2].idx())]});
    const FaceData& d = h.fd(f);
    m.control_points.insert(m.control_points.end(), d.p.begin(), d.p.end());
    if (h.rational) m.weights.insert(m.weights.end(), d.w.begin(), d.w.end());
    bool curved = false;
    for (int k = 0; k < 3; ++k) {
      const VH a = c[std::size_t(k)], b = c[std::size_t((k + 1) % 3)];
      const EH e = h.om.edge_handle(h.om.find_halfedge(a, b));
      if (h.ed(e).curve < 0) continue;
      CurveEdge ce;
      ce.triangle = t;
      ce.edge = k;
      ce.curve = h.ed(e).curve;
      ce.t0 = h.edge_t(e, a);
      ce.t1 = h.edge_t(e, b);
      m.curve_edges.push_back(std::move(ce));
      curved = true;
    }
    m.curved.push_back(curved ? 1 : 0);
  }
  return m;
}

}  // namespace bguard::opt
