#include "optimize/element_nets.hpp"

#include <cmath>
#include <limits>

#include "core/inline_rational.hpp"
#include "optimize/curve_pieces.hpp"

namespace bguard::opt {

namespace {

/// The subdivision's own number type: the nets' values are doubles (float
/// meshes) or short rationals, whose midpoint sums stay within 128 bits, so
/// InlineRational keeps them off the heap (GMP beyond that, the same exact
/// values). Callgrind, C 100 float optimisation: sub_net's mpq arithmetic was
/// 8 % of all instructions.
using Num = InlineRational;

/// An exact value handed back as a mesh number: rounded to the nearest double
/// for float meshes (HalfEdgeMesh::round_if's rule: kept exact where the
/// double would not be finite).
Rational mesh_number(const Num& v, bool to_doubles) {
  Rational out;
  if (to_doubles) {
    const double d = v.nearest();
    if (std::isfinite(d)) return rational_from_double(d);
  }
  v.assign_to(out);
  return out;
}

}  // namespace

void sub_net(int n, const std::vector<Vec2<Rational>>& p, const std::vector<Rational>& w, const std::array<Bary, 3>& d,
             std::vector<Vec2<Rational>>& out_p, std::vector<Rational>& out_w, bool to_doubles) {
  const bool rational = !w.empty();
  const std::size_t per = triangle_point_count(n);
  // Homogeneous points (w x, w y, w): de Casteljau steps with different
  // barycentric arguments evaluate the blossom.
  std::vector<std::array<Num, 3>> H(per);
  for (std::size_t q = 0; q < per; ++q) {
    if (rational) {
      const Num wq(w[q]);
      H[q] = {wq * Num(p[q].x), wq * Num(p[q].y), wq};
    } else {
      H[q] = {Num(p[q].x), Num(p[q].y), Num(1)};
    }
  }
  out_p.assign(per, {});
  out_w.assign(rational ? per : 0, Rational(1));
  // The net point from its homogeneous form (polynomial nets keep w = 1:
  // every step is a convex combination).
  auto put = [&](std::size_t pos, const std::array<Num, 3>& q) {
    if (!rational) {
      out_p[pos] = {mesh_number(q[0], to_doubles), mesh_number(q[1], to_doubles)};
      return;
    }
    out_p[pos] = {mesh_number(q[0] / q[2], to_doubles), mesh_number(q[1] / q[2], to_doubles)};
    out_w[pos] = mesh_number(q[2], to_doubles);
  };
  // Fast path (every split): each argument a corner e_a, e_b, e_c or the
  // midpoint M of a b. A corner argument only selects a sub-net and M
  // steps commute with it, so b(.., M^m, ..) is the point of the net after m
  // midpoint steps at the index the corner arguments add up to: O(n^3)
  // instead of O(n^5).
  const Rational half(1, 2);
  auto unit = [](const Bary& u) {
    int one = -1, zeros = 0;
    for (int c = 0; c < 3; ++c) {
      if (u[std::size_t(c)] == 1) one = c;
      zeros += sgn(u[std::size_t(c)]) == 0;
    }
    return zeros == 2 ? one : -1;
  };
  const bool fast = [&] {
    for (const Bary& u : d)
      if (unit(u) < 0 && !(u[0] == half && u[1] == half && sgn(u[2]) == 0)) return false;
    return true;
  }();
  if (fast) {
    const Num two(2);
    std::vector<std::vector<std::array<Num, 3>>> level{H};
    for (int m = n; m >= 1; --m) {
      const auto& L = level.back();
      std::vector<std::array<Num, 3>> next(triangle_point_count(m - 1));
      for (int a = 0; a <= m - 1; ++a)
        for (int b = 0; a + b <= m - 1; ++b) {
          const auto& pa = L[bernstein_index(m, a + 1, b)];
          const auto& pb = L[bernstein_index(m, a, b + 1)];
          auto& r = next[bernstein_index(m - 1, a, b)];
          for (int c = 0; c < (rational ? 3 : 2); ++c) r[std::size_t(c)] = (pa[std::size_t(c)] + pb[std::size_t(c)]) / two;
          if (!rational) r[2] = Num(1);
        }
      level.push_back(std::move(next));
    }
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const int cnt[3] = {i, j, n - i - j};
        int mid = 0, idx[3] = {0, 0, 0};
        for (int s = 0; s < 3; ++s) {
          const int u = unit(d[std::size_t(s)]);
          if (u < 0) mid += cnt[s];
          else idx[u] += cnt[s];
        }
        put(bernstein_index(n, i, j), level[std::size_t(mid)][bernstein_index(n - mid, idx[0], idx[1])]);
      }
    return;
  }
  std::array<std::array<Num, 3>, 3> du;
  for (int s = 0; s < 3; ++s)
    for (int c = 0; c < 3; ++c) du[std::size_t(s)][std::size_t(c)] = Num(d[std::size_t(s)][std::size_t(c)]);
  std::vector<std::array<Num, 3>> cur, next;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      cur = H;
      int m = n;
      for (int step = 0; step < n; ++step) {
        const auto& u = du[std::size_t(step < i ? 0 : step < i + j ? 1 : 2)];
        next.assign(triangle_point_count(m - 1), {});
        for (int a = 0; a <= m - 1; ++a)
          for (int b = 0; a + b <= m - 1; ++b) {
            const std::size_t pa = bernstein_index(m, a + 1, b), pb = bernstein_index(m, a, b + 1),
                              pc = bernstein_index(m, a, b);
            auto& r = next[bernstein_index(m - 1, a, b)];
            for (int c = 0; c < 3; ++c) {
              Num v = 0;
              if (sgn(u[0]) != 0) v += u[0] * cur[pa][std::size_t(c)];
              if (sgn(u[1]) != 0) v += u[1] * cur[pb][std::size_t(c)];
              if (sgn(u[2]) != 0) v += u[2] * cur[pc][std::size_t(c)];
              r[std::size_t(c)] = v;
            }
          }
        cur.swap(next);
        --m;
      }
      put(bernstein_index(n, i, j), cur[0]);
    }
}

EdgePoints curve_edge(const HalfEdgeMesh& h, int curve, const Rational& t0, const Rational& t1) {
  ExactPiece piece = canonical_piece(h.curves->curves[std::size_t(curve)], t0, t1, h.n, h.rational);
  EdgePoints e;
  for (auto& q : piece.p) e.p.push_back({h.round_if(q.x), h.round_if(q.y)});
  for (auto& q : piece.w) e.w.push_back(h.round_if(q));
  if (h.rational && e.w.empty()) e.w.assign(std::size_t(h.n + 1), Rational(1));
  return e;
}

Rational corner_weight(const HalfEdgeMesh& h, VH v) {
  if (!h.rational) return Rational(1);
  for (const FH f : h.om.vf_range(v)) {
    const auto c = h.corners(f);
    const std::size_t pos = c[0] == v ? bernstein_index(h.n, h.n, 0) : c[1] == v ? bernstein_index(h.n, 0, h.n)
                                                                                : bernstein_index(h.n, 0, 0);
    return h.fd(f).w[pos];
  }
  return Rational(1);
}

EdgePoints straight_edge(const HalfEdgeMesh& h, VH va, VH vb) {
  const Vec2<Rational>& a = h.vd(va).p;
  const Vec2<Rational>& b = h.vd(vb).p;
  // ((n - s) a + s b) / n, one gcd per number (InlineRational::small_combination).
  const Num ax(a.x), ay(a.y), bx(b.x), by(b.y);
  const Num* xs[2] = {&ax, &bx};
  const Num* ys[2] = {&ay, &by};
  EdgePoints e;
  e.p.reserve(std::size_t(h.n + 1));
  e.p.push_back(a);
  for (int s = 1; s < h.n; ++s) {
    const unsigned long c[2] = {static_cast<unsigned long>(h.n - s), static_cast<unsigned long>(s)};
    const auto m = static_cast<unsigned long>(h.n);
    e.p.push_back({mesh_number(Num::small_combination(xs, c, 2, m), h.doubles),
                   mesh_number(Num::small_combination(ys, c, 2, m), h.doubles)});
  }
  e.p.push_back(b);
  if (h.rational) {
    e.w.assign(std::size_t(h.n + 1), Rational(1));
    e.w.front() = corner_weight(h, va);
    e.w.back() = corner_weight(h, vb);
  }
  return e;
}

FaceNet assemble_net(const HalfEdgeMesh& h, const std::array<VH, 3>& corner, const std::array<EdgePoints, 3>& edge) {
  const int n = h.n;
  FaceNet f;
  f.corner = corner;
  const std::size_t per = triangle_point_count(n);
  f.p.assign(per, {});
  f.w.assign(h.rational ? per : 0, Rational(1));
  const Vec2<Rational>& a = h.vd(corner[0]).p;
  const Vec2<Rational>& b = h.vd(corner[1]).p;
  const Vec2<Rational>& c = h.vd(corner[2]).p;
  if (n >= 3) {
    // Interior point (i, j): (i a + j b + (n - i - j) c) / n.
    const Num cx[3] = {Num(a.x), Num(b.x), Num(c.x)}, cy[3] = {Num(a.y), Num(b.y), Num(c.y)};
    const Num* xs[3] = {&cx[0], &cx[1], &cx[2]};
    const Num* ys[3] = {&cy[0], &cy[1], &cy[2]};
    for (int i = 1; i < n; ++i)
      for (int j = 1; i + j < n; ++j) {
        const unsigned long k[3] = {static_cast<unsigned long>(i), static_cast<unsigned long>(j),
                                    static_cast<unsigned long>(n - i - j)};
        const auto m = static_cast<unsigned long>(n);
        f.p[bernstein_index(n, i, j)] = {mesh_number(Num::small_combination(xs, k, 3, m), h.doubles),
                                         mesh_number(Num::small_combination(ys, k, 3, m), h.doubles)};
      }
  }
  for (int k = 0; k < 3; ++k) {
    const std::vector<std::size_t> lay = edge_layout(n, k);
    for (int s = 0; s <= n; ++s) {
      f.p[lay[std::size_t(s)]] = edge[std::size_t(k)].p[std::size_t(s)];
      if (h.rational) f.w[lay[std::size_t(s)]] = edge[std::size_t(k)].w[std::size_t(s)];
    }
  }
  return f;
}

double net_max_econf(const BasisTable& B, const FaceNet& f) {
  std::vector<double> x(B.per), y(B.per), w(f.w.size());
  for (std::size_t q = 0; q < B.per; ++q) x[q] = f.p[q].x.get_d(), y[q] = f.p[q].y.get_d();
  for (std::size_t q = 0; q < w.size(); ++q) w[q] = f.w[q].get_d();
  double mx = 0;
  for (std::size_t k = 0; k < B.rule.size(); ++k) {
    double e;
    if (!energy_at(B, k, x.data(), y.data(), w.empty() ? nullptr : w.data(), &e) || !std::isfinite(e))
      return std::numeric_limits<double>::infinity();
    mx = std::max(mx, e);
  }
  return mx;
}

void count(OperatorCounts& c, OpOutcome o) {
  switch (o) {
    case OpOutcome::done: ++c.done; break;
    case OpOutcome::refused_irregular: ++c.refused_irregular; break;
    case OpOutcome::refused_limit: ++c.refused_limit; break;
    case OpOutcome::refused_topology: ++c.refused_topology; break;
    case OpOutcome::not_wanted: break;
  }
}

OpOutcome legal(const std::vector<FaceNet>& faces, const OperatorContext& ctx, bool check_limit, int n) {
  // E_limit first: a double evaluation, far cheaper than the certificate. A
  // sample with det J <= 0 in doubles (E_conf infinite) goes to the
  // certificate, so that a folding move is counted as refused irregular. A
  // certified element whose E_conf is still not finite in doubles (det J
  // below double resolution at a sample, seen on float A meshes after splits
  // of elements with det J lower bounds near 1e-20) is refused by every
  // operator, splits included: the geometric phase could not evaluate its
  // energy, and Ceres' first evaluation would fail for the whole mesh.
  bool over = false, not_finite = false;
  for (const FaceNet& f : faces) {
    const double e = net_max_econf(*ctx.basis, f);
    if (!std::isfinite(e)) not_finite = true;
    else if (check_limit && !(e < ctx.e_limit)) over = true;
  }
  if (over && !not_finite) return OpOutcome::refused_limit;
  for (const FaceNet& f : faces)
    if (!certify_net(n, f.p, f.w, *ctx.certify)) return OpOutcome::refused_irregular;
  return over || not_finite ? OpOutcome::refused_limit : OpOutcome::done;
}

void store_faces(HalfEdgeMesh& h, const std::vector<FaceNet>& faces) {
  for (const FaceNet& f : faces) {
    const HH he = h.om.find_halfedge(f.corner[0], f.corner[1]);
    const FH fh = h.om.face_handle(he);
    FaceData& d = h.fd(fh);
    d.anchor = f.corner[0];
    d.p = f.p;
    d.w = f.w;
  }
}

}  // namespace bguard::opt
