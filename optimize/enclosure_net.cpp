#include "optimize/enclosure_net.hpp"

#include <CGAL/Interval_nt.h>

#include <cmath>
#include <limits>

#include "optimize/curve_pieces.hpp"

namespace bguard::opt {

namespace {

using I = CGAL::Interval_nt<false>;

std::array<double, 2> enc(const Rational& q) {
  double d;
  if (exact_double(q, &d)) return {d, d};
  const double t = q.get_d();
  const double inf = std::numeric_limits<double>::infinity();
  if (!std::isfinite(t)) return {-inf, inf};
  const double away = std::nextafter(t, sgn(q) > 0 ? inf : -inf);
  return sgn(q) > 0 ? std::array<double, 2>{t, away} : std::array<double, 2>{away, t};
}
std::array<double, 4> enc(const Vec2<Rational>& p) {
  const auto x = enc(p.x), y = enc(p.y);
  return {x[0], x[1], y[0], y[1]};
}
I iv(const std::array<double, 2>& a) { return I(a[0], a[1]); }
I ivx(const std::array<double, 4>& a) { return I(a[0], a[1]); }
I ivy(const std::array<double, 4>& a) { return I(a[2], a[3]); }

/// One ulp outward: contains the nearest double of every number in a.
I widen(const I& a) {
  const double inf = std::numeric_limits<double>::infinity();
  return I(std::nextafter(a.inf(), -inf), std::nextafter(a.sup(), inf));
}

struct CurveIntervals {
  std::vector<I> hx, hy, hw;
  bool rational = false;
};

}  // namespace

EnclosureCache::EnclosureCache(const MeshModel& m) : m_(&m) {
  for (const auto& b : m.blocks()) {
    std::vector<double> lo, hi;
    for (const auto& q : b.original) {
      const auto e = enc(q);
      lo.push_back(e[0]), hi.push_back(e[1]);
    }
    block_lo_.push_back(std::move(lo));
    block_hi_.push_back(std::move(hi));
  }
  for (const auto& v : m.vertices()) {
    vertex_.push_back(enc(v.p));
    vertex_t_.push_back(v.kind == VertexKind::on_curve ? enc(v.t) : std::array<double, 2>{0, 0});
  }
  for (const auto& e : m.edges()) {
    std::vector<std::array<double, 4>> p;
    std::vector<std::array<double, 2>> w, l;
    for (const auto& q : e.p) p.push_back(enc(q));
    for (const auto& q : e.w) w.push_back(enc(q));
    for (const auto& q : e.lambda) l.push_back(enc(q));
    edge_p_.push_back(std::move(p));
    edge_w_.push_back(std::move(w));
    edge_lambda_.push_back(std::move(l));
    const auto a = e.kind == EdgeKind::curve ? enc(e.ta) : std::array<double, 2>{0, 0};
    const auto b = e.kind == EdgeKind::curve ? enc(e.tb) : std::array<double, 2>{0, 0};
    edge_t_.push_back({a[0], a[1], b[0], b[1]});
  }
  for (const auto& f : m.faces()) {
    std::vector<std::array<double, 4>> ab;
    for (const auto& q : f.ab) {
      const auto a = enc(q[0]), b = enc(q[1]);
      ab.push_back({a[0], a[1], b[0], b[1]});
    }
    face_ab_.push_back(std::move(ab));
  }
  for (const auto& w : m.input().weights) weights_.push_back(enc(w));
  for (const auto& c : m.curves().curves) {
    const HomogeneousCurve h = homogeneous(c);
    std::vector<std::array<double, 2>> v;
    for (std::size_t i = 0; i < h.w.size(); ++i) {
      if (c.is_polynomial()) {
        v.push_back(enc(c.poles[i].x)), v.push_back(enc(c.poles[i].y)), v.push_back({1, 1});
      } else {
        v.push_back(enc(h.xy[i].x)), v.push_back(enc(h.xy[i].y)), v.push_back(enc(h.w[i]));
      }
    }
    curve_h_.push_back(std::move(v));
  }
}

bool EnclosureCache::net(std::size_t t, const MeshModel::BlockValues& values, std::vector<verify::Enclosure>& ox,
                         std::vector<verify::Enclosure>& oy, std::vector<verify::Enclosure>& ow) const {
  const MeshModel& m = *m_;
  const int n = m.degree();
  const bool rational = m.rational(), doubles = m.doubles();
  const std::size_t per = triangle_point_count(n);
  CGAL::Protect_FPU_rounding<true> guard;
  auto value = [&](int block, int i) -> I {
    const double d = values[std::size_t(block)][i];
    const Block& b = m.blocks()[std::size_t(block)];
    if (d == b.initial[std::size_t(i)]) return I(block_lo_[std::size_t(block)][std::size_t(i)],
                                                  block_hi_[std::size_t(block)][std::size_t(i)]);
    return I(d);
  };
  for (const int b : m.triangle_blocks(t))
    for (std::size_t i = 0; i < m.blocks()[std::size_t(b)].value.size(); ++i)
      if (!std::isfinite(values[std::size_t(b)][i])) return false;
  auto curve = [&](int c) {
    CurveIntervals ci;
    const auto& h = curve_h_[std::size_t(c)];
    for (std::size_t i = 0; i < h.size(); i += 3) ci.hx.push_back(iv(h[i])), ci.hy.push_back(iv(h[i + 1])), ci.hw.push_back(iv(h[i + 2]));
    ci.rational = !m.curves().curves[std::size_t(c)].is_polynomial();
    return ci;
  };
  // Corners.
  const auto& tri = m.input().triangles[t];
  std::array<I, 3> cx, cy;
  for (int k = 0; k < 3; ++k) {
    const std::size_t v = std::size_t(tri[std::size_t(k)]);
    const VertexVar& x = m.vertices()[v];
    cx[k] = ivx(vertex_[v]), cy[k] = ivy(vertex_[v]);
    if (x.kind == VertexKind::free) {
      cx[k] = value(x.block, 0), cy[k] = value(x.block, 1);
    } else if (x.kind == VertexKind::on_side) {
      (x.axis == 0 ? cx[k] : cy[k]) = value(x.block, 0);
    } else if (x.kind == VertexKind::on_curve) {
      const double d = values[std::size_t(x.block)][0];
      if (d != m.blocks()[std::size_t(x.block)].initial[0]) {
        I px, py;
        curve_point_in(curve(x.curve), I(d), &px, &py);
        cx[k] = doubles ? widen(px) : px, cy[k] = doubles ? widen(py) : py;
      }
    }
  }
  ox.assign(per, {}), oy.assign(per, {}), ow.assign(rational ? per : 0, {});
  auto put = [](verify::Enclosure& e, const I& v) { e = {v.inf(), v.sup()}; };
  std::vector<I> ex(std::size_t(n + 1)), ey(ex.size()), ew(ex.size());
  for (int k = 0; k < 3; ++k) {
    const int id = m.triangle_refs()[t].edge[std::size_t(k)];
    const EdgeVar& e = m.edges()[std::size_t(id)];
    const bool fwd = m.triangle_refs()[t].forward[std::size_t(k)];
    const int ia = fwd ? k : (k + 1) % 3, ib = fwd ? (k + 1) % 3 : k;
    for (int s = 0; s <= n; ++s) {
      ex[std::size_t(s)] = ivx(edge_p_[std::size_t(id)][std::size_t(s)]);
      ey[std::size_t(s)] = ivy(edge_p_[std::size_t(id)][std::size_t(s)]);
      if (rational) ew[std::size_t(s)] = iv(edge_w_[std::size_t(id)][std::size_t(s)]);
    }
    if (e.kind == EdgeKind::curve) {
      auto param = [&](int end, bool& moved) -> I {
        const VertexVar& v = m.vertices()[std::size_t(end ? e.b : e.a)];
        const auto& et = edge_t_[std::size_t(id)];
        if (v.kind == VertexKind::on_curve && v.curve == e.curve) {
          const double d = values[std::size_t(v.block)][0];
          if (d != m.blocks()[std::size_t(v.block)].initial[0]) {
            moved = true;
            return I(d);
          }
        }
        return end ? I(et[2], et[3]) : I(et[0], et[1]);
      };
      bool moved = false;
      const I ta = param(0, moved), tb = param(1, moved);
      // Orientation kept: decided exactly by exact_net() when the enclosures overlap.
      const bool up = sgn(e.tb - e.ta) > 0;
      if (!(up ? ta.sup() < tb.inf() : tb.sup() < ta.inf())) return false;
      if (moved) {
        piece_in(curve(e.curve), ta, tb, n, ex.data(), ey.data(), ew.data());
        for (int s = 0; s <= n; ++s)
          if (doubles) {
            ex[std::size_t(s)] = widen(ex[std::size_t(s)]), ey[std::size_t(s)] = widen(ey[std::size_t(s)]);
            if (rational) ew[std::size_t(s)] = widen(ew[std::size_t(s)]);
          }
        if (!rational) ew.assign(ew.size(), I(1));
      }
    } else if (e.kind == EdgeKind::linear) {
      const I dx = cx[ib] - cx[ia], dy = cy[ib] - cy[ia];
      const auto& ep = edge_p_[std::size_t(id)];
      // Direction kept (a side vertex did not pass its neighbour); else the exact net decides.
      const I dir = dx * (ivx(ep.back()) - ivx(ep.front())) + dy * (ivy(ep.back()) - ivy(ep.front()));
      if (!(dir.inf() > 0)) return false;
      for (int s = 1; s < n; ++s) {
        const I l = iv(edge_lambda_[std::size_t(id)][std::size_t(s)]);
        const I px = cx[ia] + l * dx, py = cy[ia] + l * dy;
        ex[std::size_t(s)] = doubles ? widen(px) : px;
        ey[std::size_t(s)] = doubles ? widen(py) : py;
      }
    } else {
      for (int s = 1; s < n; ++s) ex[std::size_t(s)] = value(e.block, 2 * (s - 1)), ey[std::size_t(s)] = value(e.block, 2 * (s - 1) + 1);
    }
    ex[0] = cx[ia], ey[0] = cy[ia], ex[std::size_t(n)] = cx[ib], ey[std::size_t(n)] = cy[ib];
    const std::vector<std::size_t> lay = edge_layout(n, k);
    for (int s = 0; s <= n; ++s) {
      const std::size_t src = std::size_t(fwd ? s : n - s);
      put(ox[lay[std::size_t(s)]], ex[src]);
      put(oy[lay[std::size_t(s)]], ey[src]);
      if (rational) put(ow[lay[std::size_t(s)]], ew[src]);
    }
  }
  const std::vector<std::size_t> inner = interior_layout(n);
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const std::size_t pos = inner[i];
    const FaceVar& f = m.faces()[t];
    if (f.affine) {
      const auto& ab = face_ab_[t][i];
      const I a(ab[0], ab[1]), b(ab[2], ab[3]);
      const I px = cx[0] + a * (cx[1] - cx[0]) + b * (cx[2] - cx[0]);
      const I py = cy[0] + a * (cy[1] - cy[0]) + b * (cy[2] - cy[0]);
      put(ox[pos], doubles ? widen(px) : px);
      put(oy[pos], doubles ? widen(py) : py);
    } else {
      put(ox[pos], value(f.block, int(2 * i)));
      put(oy[pos], value(f.block, int(2 * i + 1)));
    }
    if (rational) put(ow[pos], iv(weights_[t * per + pos]));
  }
  return true;
}

}  // namespace bguard::opt
