#include "optimize/mesh_model.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>
#include <set>

namespace bguard::opt {

std::vector<std::size_t> edge_layout(int n, int k) {
  std::vector<std::size_t> pos(std::size_t(n + 1));
  for (int s = 0; s <= n; ++s)
    pos[std::size_t(s)] = k == 0 ? bernstein_index(n, n - s, s) : k == 1 ? bernstein_index(n, 0, n - s)
                                                                          : bernstein_index(n, s, 0);
  return pos;
}

std::vector<std::size_t> interior_layout(int n) {
  std::vector<std::size_t> pos;
  for (int i = n; i >= 0; --i)
    for (int j = n - i; j >= 0; --j)
      if (i >= 1 && j >= 1 && n - i - j >= 1) pos.push_back(bernstein_index(n, i, j));
  return pos;
}

namespace {

std::string q(const Rational& x) {
  std::string s = rational_to_string(x);
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}
std::string pt(const Vec2<Rational>& p) { return "(" + q(p.x) + ", " + q(p.y) + ")"; }
Rational nearest(const Rational& v) {
  const double d = nearest_double(v);
  return std::isfinite(d) ? rational_from_double(d) : v;
}
std::string tri_edge(std::size_t t, int k) { return "triangle " + std::to_string(t) + " edge " + std::to_string(k); }

}  // namespace

Rational MeshModel::round_if(const Rational& v) const { return opt_.doubles && !short_dyadic(v) ? nearest(v) : v; }

MeshModel::MeshModel(const Mesh<Rational>& mesh, const CurveSet& curves, const ModelOptions& opt)
    : mesh_(&mesh), curves_(&curves), opt_(opt) {
  n_ = mesh.degree;
  rational_ = !mesh.weights.empty();
  const int n = n_;
  const std::size_t per = mesh.points_per_triangle();
  const std::size_t nv = mesh.vertices.size();
  for (const auto& c : curves.curves) curve_d_.push_back(bguard::opt::curve_doubles(c));
  std::vector<std::vector<std::size_t>> lay(3);
  for (int k = 0; k < 3; ++k) lay[std::size_t(k)] = edge_layout(n, k);

  // Corners are the vertices.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto v = mesh.triangles[t][std::size_t(k)];
      if (v < 0 || std::size_t(v) >= nv) throw ModelError("triangle " + std::to_string(t) + ": vertex index out of range");
      const std::size_t pos = lay[std::size_t(k)][0];
      if (mesh.control_points[t * per + pos] != mesh.vertices[std::size_t(v)])
        throw ModelError("triangle " + std::to_string(t) + ": corner " + std::to_string(k) +
                         " control point is not vertex " + std::to_string(v));
    }

  // Edges, shared control points (C0: BG Sec. 3.4 "Shared edges").
  std::map<std::pair<std::int64_t, std::int64_t>, int> edge_id;
  tris_.resize(mesh.triangles.size());
  // mpq_class's move is not noexcept, so a growing vector of EdgeVar (or
  // Block) copies every rational it holds; reserve the bound instead
  // (callgrind, C 100 optimisation: the copies were 1 % of all instructions).
  edges_.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::int64_t va = tri[std::size_t(k)], vb = tri[std::size_t((k + 1) % 3)];
      if (va == vb) throw ModelError("triangle " + std::to_string(t) + " repeats vertex " + std::to_string(va));
      const auto key = std::make_pair(std::min(va, vb), std::max(va, vb));
      std::vector<Vec2<Rational>> p(std::size_t(n + 1));
      std::vector<Rational> w(rational_ ? std::size_t(n + 1) : 0);
      for (int s = 0; s <= n; ++s) {
        p[std::size_t(s)] = mesh.control_points[t * per + lay[std::size_t(k)][std::size_t(s)]];
        if (rational_) w[std::size_t(s)] = mesh.weights[t * per + lay[std::size_t(k)][std::size_t(s)]];
      }
      auto it = edge_id.find(key);
      if (it == edge_id.end()) {
        EdgeVar e;
        e.a = va, e.b = vb, e.p = std::move(p), e.w = std::move(w);
        for (const auto& x : e.w) e.wd.push_back(x.get_d());
        e.triangles.push_back(t);
        edge_id[key] = int(edges_.size());
        tris_[t].edge[std::size_t(k)] = int(edges_.size());
        tris_[t].forward[std::size_t(k)] = true;
        edges_.push_back(std::move(e));
        continue;
      }
      EdgeVar& e = edges_[std::size_t(it->second)];
      const bool fwd = e.a == va;
      if (e.triangles.size() >= 2)
        throw ModelError(tri_edge(t, k) + ": the edge (" + std::to_string(va) + ", " + std::to_string(vb) +
                         ") has more than two triangles");
      if (fwd) throw ModelError(tri_edge(t, k) + ": inconsistent orientation with triangle " + std::to_string(e.triangles[0]));
      for (int s = 0; s <= n; ++s) {
        const std::size_t r = std::size_t(n - s);
        if (p[std::size_t(s)] != e.p[r] || (rational_ && w[std::size_t(s)] != e.w[r]))
          throw ModelError(tri_edge(t, k) + ": control point " + std::to_string(s) + " differs from triangle " +
                           std::to_string(e.triangles[0]) + "'s copy of the shared edge (the mesh is not C0)");
      }
      e.triangles.push_back(t);
      tris_[t].edge[std::size_t(k)] = it->second;
      tris_[t].forward[std::size_t(k)] = false;
    }
  }

  // Curve tags: exactly the canonical pieces of their curves.
  std::vector<std::vector<std::pair<int, Rational>>> vtags(nv);
  for (std::size_t i = 0; i < mesh.curve_edges.size(); ++i) {
    const CurveEdge& ce = mesh.curve_edges[i];
    const std::string where = "curve_edges[" + std::to_string(i) + "]";
    if (ce.triangle < 0 || std::size_t(ce.triangle) >= mesh.triangles.size() || ce.edge < 0 || ce.edge > 2)
      throw ModelError(where + ": no such triangle edge");
    if (ce.curve < 0 || std::size_t(ce.curve) >= curves.curves.size())
      throw ModelError(where + ": curve " + std::to_string(ce.curve) + " does not exist in the curves file");
    const InputCurve& c = curves.curves[std::size_t(ce.curve)];
    const std::size_t t = std::size_t(ce.triangle);
    const int k = ce.edge;
    if (!degree_fits(c, n))
      throw ModelError("degree mismatch: " + where + " (" + tri_edge(t, k) + ") is on curve " +
                       std::to_string(ce.curve) + " of degree " + std::to_string(c.degree()) +
                       (c.is_polynomial() ? "" : " (rational: needs mesh degree >= degree + 1)") + ", the mesh has degree " +
                       std::to_string(n));
    if (!c.is_polynomial() && !rational_)
      throw ModelError(where + ": curve " + std::to_string(ce.curve) + " is rational but the mesh has no weights");
    if (ce.t0 == ce.t1 || ce.t0 < c.t_start || ce.t0 > c.t_end || ce.t1 < c.t_start || ce.t1 > c.t_end)
      throw ModelError(where + ": interval [" + q(ce.t0) + ", " + q(ce.t1) + "] is empty or outside curve " +
                       std::to_string(ce.curve) + "'s range");
    EdgeVar& e = edges_[std::size_t(tris_[t].edge[std::size_t(k)])];
    const bool fwd = tris_[t].forward[std::size_t(k)];
    const Rational ta = fwd ? ce.t0 : ce.t1, tb = fwd ? ce.t1 : ce.t0;
    if (e.kind == EdgeKind::curve) {
      if (e.curve != int(ce.curve) || e.ta != ta || e.tb != tb)
        throw ModelError(where + ": the other side of " + tri_edge(t, k) + " is tagged differently");
      continue;
    }
    const ExactPiece piece = canonical_piece(c, ta, tb, n, rational_);
    for (int s = 0; s <= n; ++s) {
      Vec2<Rational> want = piece.p[std::size_t(s)];
      want = {round_if(want.x), round_if(want.y)};
      if (e.p[std::size_t(s)] != want)
        throw ModelError("the mesh does not belong to the curves: " + tri_edge(t, k) + " on curve " +
                         std::to_string(ce.curve) + " [" + q(ce.t0) + ", " + q(ce.t1) + "]: control point " +
                         std::to_string(s) + " (from " + (fwd ? "corner " : "the other corner ") + std::to_string(k) +
                         ") is " + pt(e.p[std::size_t(s)]) + ", the curve's is " + pt(want));
      if (rational_ && e.w[std::size_t(s)] != round_if(piece.w[std::size_t(s)]))
        throw ModelError("the mesh does not belong to the curves: " + tri_edge(t, k) + " on curve " +
                         std::to_string(ce.curve) + ": weight " + std::to_string(s) + " is " + q(e.w[std::size_t(s)]) +
                         ", the curve's is " + q(round_if(piece.w[std::size_t(s)])));
    }
    e.kind = EdgeKind::curve;
    e.curve = int(ce.curve);
    e.ta = ta, e.tb = tb;
    vtags[std::size_t(e.a)].push_back({e.curve, ta});
    vtags[std::size_t(e.b)].push_back({e.curve, tb});
  }

  // Boundary edges, straight edges.
  const bool bbox = mesh.domain == DomainMode::bbox;
  const Vec2<Rational>& lo = mesh.rectangle[0];
  const Vec2<Rational>& hi = mesh.rectangle[1];
  std::vector<bool> on_boundary(nv, false);
  std::vector<int> curve_edges_at(nv, 0);
  auto set_linear = [&](EdgeVar& e) {
    const Vec2<Rational> d = e.p.back() - e.p.front();
    const Rational dd = dot(d, d);
    bool collinear = true;
    for (const auto& p : e.p) collinear &= sgn(cross(p - e.p.front(), d)) == 0;
    e.lambda.clear();
    e.lambda_d.clear();
    if (collinear) {
      for (const auto& p : e.p) e.lambda.push_back(dot(p - e.p.front(), d) / dd);
    } else if (opt.doubles) {
      // A float mesh's straight edge: points on the chord rounded to doubles
      // (backends/straight_element.hpp), each within a few ulps of it; it is
      // kept as the rounded combination a + lambda_s (b - a), lambda_s the
      // exact projection (so an unmoved edge may change by an ulp).
      const Vec2<double> a = convert<double>(e.p.front()), b = convert<double>(e.p.back());
      const double scale = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
      const double len = std::sqrt(to_double(dd));
      for (const auto& p : e.p) {
        if (std::fabs(to_double(cross(p - e.p.front(), d))) > 8 * DBL_EPSILON * scale * len) return false;
        e.lambda.push_back(dot(p - e.p.front(), d) / dd);
      }
    } else {
      return false;
    }
    for (const auto& l : e.lambda) e.lambda_d.push_back(l.get_d());
    e.kind = EdgeKind::linear;
    return true;
  };
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    EdgeVar& e = edges_[i];
    const bool boundary = e.triangles.size() == 1;
    if (boundary) on_boundary[std::size_t(e.a)] = on_boundary[std::size_t(e.b)] = true;
    if (e.kind == EdgeKind::curve) {
      ++curve_edges_at[std::size_t(e.a)], ++curve_edges_at[std::size_t(e.b)];
      continue;
    }
    if (boundary) {
      bool side = false;
      if (bbox)
        for (int s = 0; s < 4 && !side; ++s) {
          side = true;
          for (const auto& p : e.p) {
            const Rational& c = s % 2 == 0 ? p.y : p.x;
            const Rational& want = s == 0 ? lo.y : s == 1 ? hi.x : s == 2 ? hi.y : lo.x;
            if (c != want) side = false;
          }
        }
      if (!side)
        throw ModelError("triangle " + std::to_string(e.triangles[0]) + ": boundary edge (" + std::to_string(e.a) +
                         ", " + std::to_string(e.b) + ") is on no curve" + (bbox ? " and no side of the rectangle" : ""));
      set_linear(e);
      continue;
    }
    if (opt.keep_straight) set_linear(e);
  }

  // Vertices.
  verts_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    VertexVar& x = verts_[v];
    x.p = mesh.vertices[v];
    x.pd = {x.p.x.get_d(), x.p.y.get_d()};
    const auto& tags = vtags[v];
    if (!tags.empty()) {
      bool one = true;
      for (const auto& tg : tags) one &= tg.first == tags[0].first && tg.second == tags[0].second;
      const InputCurve& c = curves.curves[std::size_t(tags[0].first)];
      if (one && curve_edges_at[v] == 2 && c.t_start < tags[0].second && tags[0].second < c.t_end) {
        x.kind = VertexKind::on_curve;
        x.curve = tags[0].first;
        x.t = tags[0].second;
      }
      continue;  // otherwise fixed: a curve end point or branch point
    }
    if (!on_boundary[v]) {
      x.kind = VertexKind::free;
      continue;
    }
    if (bbox) {
      const bool sx = x.p.x == lo.x || x.p.x == hi.x, sy = x.p.y == lo.y || x.p.y == hi.y;
      if (sx != sy) {
        x.kind = VertexKind::on_side;
        x.axis = sx ? 1 : 0;  // on a vertical side y varies
      }
    }
  }

  // Faces.
  const std::vector<std::size_t> inner = interior_layout(n);
  faces_.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size() && !inner.empty(); ++t) {
    FaceVar& f = faces_[t];
    bool straight = opt.keep_straight;
    for (int k = 0; k < 3; ++k) straight &= edges_[std::size_t(tris_[t].edge[std::size_t(k)])].kind == EdgeKind::linear;
    if (!straight) continue;
    const auto& tri = mesh.triangles[t];
    const Vec2<Rational>& a = mesh.vertices[std::size_t(tri[0])];
    const Vec2<Rational> u = mesh.vertices[std::size_t(tri[1])] - a, w = mesh.vertices[std::size_t(tri[2])] - a;
    const Rational det = cross(u, w);
    if (sgn(det) == 0) continue;
    f.affine = true;
    for (const std::size_t pos : inner) {
      const Vec2<Rational> d = mesh.control_points[t * per + pos] - a;
      std::array<Rational, 2> ab{cross(d, w) / det, cross(u, d) / det};
      f.ab_d.push_back({ab[0].get_d(), ab[1].get_d()});
      f.ab.push_back(std::move(ab));
    }
  }

  // Parameter blocks (at most one per vertex, edge and face).
  blocks_.reserve(verts_.size() + edges_.size() + mesh.triangles.size());
  auto add_block = [&](std::vector<Rational> vals) {
    Block b;
    for (auto& v : vals) {
      const double d = nearest_double(v);
      b.initial.push_back(d);
      b.value.push_back(d);
    }
    b.original = std::move(vals);
    blocks_.push_back(std::move(b));
    return int(blocks_.size()) - 1;
  };
  for (auto& x : verts_) {
    if (x.kind == VertexKind::free) x.block = add_block({x.p.x, x.p.y});
    else if (x.kind == VertexKind::on_curve) x.block = add_block({x.t});
    else if (x.kind == VertexKind::on_side) x.block = add_block({x.axis == 0 ? x.p.x : x.p.y});
  }
  for (auto& e : edges_)
    if (e.kind == EdgeKind::free && n >= 2) {
      std::vector<Rational> vals;
      for (int s = 1; s < n; ++s) vals.push_back(e.p[std::size_t(s)].x), vals.push_back(e.p[std::size_t(s)].y);
      e.block = add_block(std::move(vals));
    }
  for (std::size_t t = 0; t < faces_.size() && !inner.empty(); ++t)
    if (!faces_[t].affine) {
      std::vector<Rational> vals;
      for (const std::size_t pos : inner) vals.push_back(mesh.control_points[t * per + pos].x),
                                          vals.push_back(mesh.control_points[t * per + pos].y);
      faces_[t].block = add_block(std::move(vals));
    }
  cache_key_.resize(edges_.size());
  cache_.resize(edges_.size());
  cache_valid_.assign(edges_.size(), false);
}

std::vector<int> MeshModel::triangle_blocks(std::size_t t) const {
  std::vector<int> out;
  auto add = [&](int b) {
    if (b >= 0 && std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
  };
  for (int k = 0; k < 3; ++k) add(verts_[std::size_t(mesh_->triangles[t][std::size_t(k)])].block);
  for (int k = 0; k < 3; ++k) add(edges_[std::size_t(tris_[t].edge[std::size_t(k)])].block);
  if (!faces_.empty()) add(faces_[t].block);
  return out;
}

MeshModel::BlockValues MeshModel::current() const {
  BlockValues v;
  for (const auto& b : blocks_) v.push_back(b.value.data());
  return v;
}

Rational MeshModel::value(int block, int i, const BlockValues& values) const {
  const double d = values[std::size_t(block)][i];
  const Block& b = blocks_[std::size_t(block)];
  if (d == b.initial[std::size_t(i)]) return b.original[std::size_t(i)];
  return rational_from_double(d);
}

Vec2<Rational> MeshModel::vertex_position(std::size_t v, const BlockValues& values, Rational* t) const {
  const VertexVar& x = verts_[v];
  switch (x.kind) {
    case VertexKind::fixed: return x.p;
    case VertexKind::free: return {value(x.block, 0, values), value(x.block, 1, values)};
    case VertexKind::on_side: {
      Vec2<Rational> p = x.p;
      (x.axis == 0 ? p.x : p.y) = value(x.block, 0, values);
      return p;
    }
    case VertexKind::on_curve: {
      const Rational tt = value(x.block, 0, values);
      if (t) *t = tt;
      if (tt == x.t) return x.p;
      const Vec2<Rational> p = curve_point(curves_->curves[std::size_t(x.curve)], tt);
      return {round_if(p.x), round_if(p.y)};
    }
  }
  return x.p;
}

Rational MeshModel::edge_param(const EdgeVar& e, int end, const BlockValues& values) const {
  const VertexVar& x = verts_[std::size_t(end ? e.b : e.a)];
  if (x.kind == VertexKind::on_curve && x.curve == e.curve) return value(x.block, 0, values);
  return end ? e.tb : e.ta;
}

bool MeshModel::exact_net(std::size_t t, const BlockValues& values, std::vector<Vec2<Rational>>& p,
                          std::vector<Rational>& w) const {
  const int n = n_;
  const std::size_t per = triangle_point_count(n);
  for (const int b : triangle_blocks(t))
    for (std::size_t i = 0; i < blocks_[std::size_t(b)].value.size(); ++i)
      if (!std::isfinite(values[std::size_t(b)][i])) return false;
  p.assign(per, Vec2<Rational>());
  w.assign(rational_ ? per : 0, Rational(1));
  const auto& tri = mesh_->triangles[t];
  std::array<Vec2<Rational>, 3> corner;
  for (int k = 0; k < 3; ++k) corner[std::size_t(k)] = vertex_position(std::size_t(tri[std::size_t(k)]), values);
  std::vector<Vec2<Rational>> ep(std::size_t(n + 1));
  std::vector<Rational> ew;
  for (int k = 0; k < 3; ++k) {
    const int id = tris_[t].edge[std::size_t(k)];
    const EdgeVar& e = edges_[std::size_t(id)];
    const bool fwd = tris_[t].forward[std::size_t(k)];
    const Vec2<Rational>& a = corner[std::size_t(fwd ? k : (k + 1) % 3)];
    const Vec2<Rational>& b = corner[std::size_t(fwd ? (k + 1) % 3 : k)];
    ew = e.w;
    if (e.kind == EdgeKind::curve) {
      const Rational ta = edge_param(e, 0, values), tb = edge_param(e, 1, values);
      if (sgn(tb - ta) != sgn(e.tb - e.ta)) return false;  // a sliding vertex passed its neighbour
      if (ta == e.ta && tb == e.tb) {
        ep = e.p;
      } else {
        if (!cache_valid_[std::size_t(id)] || cache_key_[std::size_t(id)].first != ta ||
            cache_key_[std::size_t(id)].second != tb) {
          ExactPiece piece = canonical_piece(curves_->curves[std::size_t(e.curve)], ta, tb, n, rational_);
          for (auto& q : piece.p) q = {round_if(q.x), round_if(q.y)};
          for (auto& q : piece.w) q = round_if(q);
          cache_[std::size_t(id)] = std::move(piece);
          cache_key_[std::size_t(id)] = {ta, tb};
          cache_valid_[std::size_t(id)] = true;
        }
        ep = cache_[std::size_t(id)].p;
        if (rational_) ew = cache_[std::size_t(id)].w;
      }
    } else if (e.kind == EdgeKind::linear) {
      const Vec2<Rational> d = b - a;
      if (sgn(dot(d, e.p.back() - e.p.front())) <= 0) return false;  // a side vertex passed its neighbour
      for (int s = 0; s <= n; ++s) {
        const Vec2<Rational> q = a + e.lambda[std::size_t(s)] * d;
        ep[std::size_t(s)] = {round_if(q.x), round_if(q.y)};
      }
      ep.front() = a, ep.back() = b;
    } else {
      ep.front() = a, ep.back() = b;
      for (int s = 1; s < n; ++s)
        ep[std::size_t(s)] = {value(e.block, 2 * (s - 1), values), value(e.block, 2 * (s - 1) + 1, values)};
    }
    const std::vector<std::size_t> lay = edge_layout(n, k);
    for (int s = 0; s <= n; ++s) {
      const std::size_t src = std::size_t(fwd ? s : n - s);
      p[lay[std::size_t(s)]] = ep[src];
      if (rational_) w[lay[std::size_t(s)]] = ew[src];
    }
  }
  const std::vector<std::size_t> inner = interior_layout(n);
  const FaceVar* f = faces_.empty() ? nullptr : &faces_[t];
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const std::size_t pos = inner[i];
    if (f->affine) {
      const Vec2<Rational> q = corner[0] + f->ab[i][0] * (corner[1] - corner[0]) + f->ab[i][1] * (corner[2] - corner[0]);
      p[pos] = {round_if(q.x), round_if(q.y)};
    } else {
      p[pos] = {value(f->block, int(2 * i), values), value(f->block, int(2 * i + 1), values)};
    }
    if (rational_) w[pos] = mesh_->weights[t * per + pos];
  }
  return true;
}

Mesh<Rational> MeshModel::to_mesh(const BlockValues& values) const {
  Mesh<Rational> m = *mesh_;
  const std::size_t per = m.points_per_triangle();
  std::vector<Vec2<Rational>> p;
  std::vector<Rational> w;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (!exact_net(t, values, p, w)) throw std::logic_error("to_mesh: an uncertified state");
    for (std::size_t i = 0; i < per; ++i) {
      m.control_points[t * per + i] = p[i];
      if (rational_) m.weights[t * per + i] = w[i];
    }
  }
  for (std::size_t v = 0; v < m.vertices.size(); ++v) m.vertices[v] = vertex_position(v, values);
  for (auto& ce : m.curve_edges) {
    const std::size_t t = std::size_t(ce.triangle);
    const EdgeVar& e = edges_[std::size_t(tris_[t].edge[std::size_t(ce.edge)])];
    const Rational ta = edge_param(e, 0, values), tb = edge_param(e, 1, values);
    const bool fwd = tris_[t].forward[std::size_t(ce.edge)];
    ce.t0 = fwd ? ta : tb;
    ce.t1 = fwd ? tb : ta;
  }
  return m;
}

std::size_t MeshModel::count(VertexKind k) const {
  std::size_t c = 0;
  for (const auto& v : verts_) c += v.kind == k;
  return c;
}
std::size_t MeshModel::count(EdgeKind k) const {
  std::size_t c = 0;
  for (const auto& e : edges_) c += e.kind == k;
  return c;
}

}  // namespace bguard::opt
