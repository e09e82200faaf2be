// The random datasets A, B, C, D (BG 2020 Sec. 5.2) and their rational
// variants (RBG 2022 Sec. 5). See docs/datasets.md for the recipes.
#include "datasets_gen/random_sets.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace bguard::gen {

namespace {

// ------------------------------------------------------------------ shapes
enum class Shape { flat, bend, s_shape, tight };

Shape random_shape(Rng& rng, double p_tight) {
  const double u = rng.unit();
  if (u < p_tight) return Shape::tight;
  const double v = (u - p_tight) / (1 - p_tight);
  if (v < 0.25) return Shape::flat;
  if (v < 0.6) return Shape::bend;
  return Shape::s_shape;
}

/// Control points of a curve of degree n from a to b: inner points at
/// jittered chord positions with normal offsets (relative to the chord length)
/// giving near-straight curves, C-shaped bends, S-shapes (alternating sides)
/// and tight bends (tall, pinched arches).
std::vector<DPt> chord_curve(Rng& rng, DPt a, DPt b, int n, Shape sh) {
  const DPt d = b - a, nrm = dperp(d);
  std::vector<DPt> p(n + 1);
  p[0] = a;
  p[n] = b;
  const double sign = rng.chance(0.5) ? 1.0 : -1.0;
  for (int k = 1; k < n; ++k) {
    double f = (double(k) + rng.uniform(-0.3, 0.3)) / double(n);
    double o = 0;
    switch (sh) {
      case Shape::flat: o = rng.uniform(-0.06, 0.06); break;
      case Shape::bend: o = sign * rng.uniform(0.12, 0.5); break;
      case Shape::s_shape: o = sign * ((k % 2) ? 1.0 : -1.0) * rng.uniform(0.12, 0.45); break;
      case Shape::tight:
        o = sign * rng.uniform(0.6, 1.1);
        f = 0.5 + (f - 0.5) * 0.4;
        break;
    }
    p[k] = a + f * d + o * nrm;
  }
  return p;
}

std::vector<IPt> snap_all(const std::vector<DPt>& p) {
  std::vector<IPt> out;
  out.reserve(p.size());
  for (const auto& q : p) out.push_back(snap(q));
  return out;
}

void assign_weights(Rng& rng, LCurve& c) {
  const std::size_t m = c.poles.size();
  c.weights.assign(m, Rational(1));
  for (std::size_t k = 1; k + 1 < m; ++k) c.weights[k] = random_weight(rng);
  if (m == 2) c.weights.clear();  // a line has no inner control point
}

/// Curves named in violations (both of a pair).
std::set<long> offending(const InputCheckResult& r) {
  std::set<long> s;
  for (const auto& v : r.violations) {
    if (v.curve_a >= 0) s.insert(v.curve_a);
    if (v.curve_b >= 0) s.insert(v.curve_b);
  }
  return s;
}

Instance finish(std::vector<LCurve> cs, const RandomParams& p, DomainMode mode, std::size_t rejections,
                const InputCheckResult& r) {
  Instance in;
  in.set = to_curve_set(cs, p.unit, mode);
  in.rejections = rejections;
  in.proof = r.stats;
  return in;
}

[[noreturn]] void budget_exhausted(const char* what) {
  throw std::runtime_error(std::string("generator ") + what + ": rejection budget exhausted");
}

// ------------------------------------------------------------------ loops (A, B)
/// Vertices of a random star-shaped loop around the centre c: strictly
/// increasing jittered angles, radii from a few random harmonics plus jitter,
/// spikes and notches (narrow features).
struct Loop {
  IPt c;
  double R = 0;
  std::vector<IPt> V;   ///< vertices, lattice
  std::vector<DPt> u;   ///< unit directions of V - c
  std::vector<double> r;
};

Loop star_loop(Rng& rng, std::size_t N) {
  Loop L;
  L.c = {kLattice / 2, kLattice / 2};
  L.R = 0.48 * double(kLattice);
  double amp[4], phase[4];
  for (int k = 0; k < 4; ++k) {
    amp[k] = rng.uniform(-0.09, 0.09);
    phase[k] = rng.uniform(0, 2 * kPi);
  }
  for (std::size_t i = 0; i < N; ++i) {
    const double theta = 2 * kPi * (double(i) + rng.uniform(-0.3, 0.3)) / double(N);
    double base = 0.65 + rng.uniform(-0.06, 0.06);
    for (int k = 0; k < 4; ++k) base += amp[k] * det_cos(double(k + 2) * theta + phase[k]);
    const double s = rng.unit();
    if (s < 0.08) base += 0.25;       // spike
    else if (s < 0.13) base -= 0.25;  // notch
    base = std::clamp(base, 0.25, 0.98);
    const DPt dir = unit_dir(theta);
    L.V.push_back(snap(to_d(L.c) + (L.R * base) * dir));
    const DPt v = to_d(isub(L.V.back(), L.c));
    L.u.push_back((1.0 / dnorm(v)) * v);
    L.r.push_back(dnorm(v));
  }
  return L;
}

/// Strictly inside the open angular sector between the rays c->V[i] and c->V[i+1]?
bool in_sector(const Loop& L, std::size_t i, IPt P) {
  const std::size_t N = L.V.size();
  const IPt a = isub(L.V[i], L.c), b = isub(L.V[(i + 1) % N], L.c), q = isub(P, L.c);
  return icross(a, q) > 0 && icross(q, b) > 0;
}

/// A point in sector i at angular fraction f and radius rho (lattice units);
/// the fraction is moved toward the middle until the snapped point is inside.
IPt sector_point(const Loop& L, std::size_t i, double f, double rho) {
  const std::size_t N = L.V.size();
  for (int tries = 0; tries < 40; ++tries) {
    DPt g = (1 - f) * L.u[i] + f * L.u[(i + 1) % N];
    g = (1.0 / dnorm(g)) * g;
    const IPt P = snap(to_d(L.c) + rho * g);
    if (in_sector(L, i, P)) return P;
    f = 0.5 + (f - 0.5) * 0.7;
  }
  DPt g = 0.5 * (L.u[i] + L.u[(i + 1) % N]);
  return snap(to_d(L.c) + rho * ((1.0 / dnorm(g)) * g));
}

/// Inner control points k in [k0, k1] of loop curve i (degree n): radial
/// S-shapes, bends and tight excursions inside the sector. sharp0 / sharp1 > 0
/// pull the first / last inner point onto the vertex's ray (sharp corners).
void loop_inner(Rng& rng, const Loop& L, std::size_t i, int n, int k0, int k1, double sharp0, double sharp1,
                std::vector<IPt>& poles) {
  const std::size_t N = L.V.size();
  const Shape sh = random_shape(rng, 0.15);
  const double sign = rng.chance(0.5) ? 1.0 : -1.0;
  const double ri = L.r[i], rj = L.r[(i + 1) % N];
  for (int k = k0; k <= k1; ++k) {
    double f = std::clamp((double(k) + rng.uniform(-0.35, 0.35)) / double(n), 0.03, 0.97);
    double o = 0;
    switch (sh) {
      case Shape::flat: o = rng.uniform(-0.02, 0.02); break;
      case Shape::bend: o = sign * rng.uniform(0.04, 0.2); break;
      case Shape::s_shape: o = sign * ((k % 2) ? 1.0 : -1.0) * rng.uniform(0.04, 0.18); break;
      case Shape::tight: o = sign * rng.uniform(0.2, 0.4); break;
    }
    if (k == 1 && sharp0 != 0) {
      f = rng.uniform(0.005, 0.03);
      o = sharp0 * rng.uniform(0.1, 0.25);
    }
    if (k == n - 1 && sharp1 != 0) {
      f = 1 - rng.uniform(0.005, 0.03);
      o = sharp1 * rng.uniform(0.1, 0.25);
    }
    const double rho = std::clamp((1 - f) * ri + f * rj + o * L.R, 0.1 * L.R, 1.02 * L.R);
    poles[k] = sector_point(L, i, f, rho);
  }
}

}  // namespace

// ------------------------------------------------------------------ A
Instance generate_A(Rng& rng, const RandomParams& p) {
  const int n = p.degree;
  const std::size_t N = p.curves;
  std::size_t rejections = 0;
  for (int restart = 0; restart < 50; ++restart) {
    const Loop L = star_loop(rng, N);
    // Sharp corners: at about 1 vertex in 8 both neighbouring inner points lie
    // near the vertex's ray on the same radial side (angle of a few degrees or less).
    std::vector<double> sharp(N, 0.0);
    for (auto& s : sharp)
      if (rng.chance(0.12)) s = rng.chance(0.5) ? 1.0 : -1.0;
    std::vector<LCurve> cs(N);
    auto make = [&](std::size_t i) {
      LCurve& c = cs[i];
      c.poles.assign(n + 1, IPt{});
      c.poles[0] = L.V[i];
      c.poles[n] = L.V[(i + 1) % N];
      if (n >= 2) loop_inner(rng, L, i, n, 1, n - 1, sharp[i], sharp[(i + 1) % N], c.poles);
      c.weights.clear();
      if (p.rational) assign_weights(rng, c);
      c.id = "A." + std::to_string(i);
    };
    for (std::size_t i = 0; i < N; ++i) make(i);
    for (int round = 0; round < 30; ++round) {
      InputCheckResult r;
      const CurveSet set = to_curve_set(cs, p.unit, DomainMode::closed);
      if (prove(set, &r)) return finish(std::move(cs), p, DomainMode::closed, rejections, r);
      ++rejections;
      if (n < 2) break;  // nothing to resample but the vertices
      for (long i : offending(r)) {
        sharp[i] = 0;  // a failing sharp corner is retried as an ordinary one
        make(std::size_t(i));
      }
    }
  }
  budget_exhausted("A");
}

// ------------------------------------------------------------------ B
Instance generate_B(Rng& rng, const RandomParams& p) {
  const int n = p.degree;
  const std::size_t N = p.curves;
  std::size_t rejections = 0;
  for (int restart = 0; restart < 50; ++restart) {
    Loop L = star_loop(rng, N);
    std::vector<LCurve> cs(N);
    if (n == 2) {
      // Closed quadratic B-spline: curve i runs from mid(Q_i, Q_i+1) over
      // Q_i+1 to mid(Q_i+1, Q_i+2); even lattice points make the midpoints
      // exact. C1 at every joint (G1 when rational).
      std::vector<IPt> Q(N);
      for (std::size_t i = 0; i < N; ++i) Q[i] = {L.V[i].x & ~std::int64_t(1), L.V[i].y & ~std::int64_t(1)};
      auto mid = [&](std::size_t i) {
        const IPt a = Q[i % N], b = Q[(i + 1) % N];
        return IPt{(a.x + b.x) / 2, (a.y + b.y) / 2};
      };
      for (std::size_t i = 0; i < N; ++i) {
        cs[i].poles = {mid(i), Q[(i + 1) % N], mid(i + 1)};
        if (p.rational) assign_weights(rng, cs[i]);
        cs[i].id = "B." + std::to_string(i);
      }
      InputCheckResult r;
      if (prove(to_curve_set(cs, p.unit, DomainMode::closed), &r))
        return finish(std::move(cs), p, DomainMode::closed, rejections, r);
      ++rejections;
      continue;
    }
    // Tangent handle D_i at each vertex: p1 of curve i is V_i + D_i, p_{n-1}
    // of curve i-1 is V_i - D_i (equal derivatives n*D_i: C1). The handle's
    // direction has a positive component along the loop's angular direction,
    // so the two handle points fall into the two sectors at V_i.
    std::vector<IPt> D(N);
    std::vector<Rational> omega(N, Rational(1));
    auto handle = [&](std::size_t i) {
      const std::size_t ip = (i + 1) % N, im = (i + N - 1) % N;
      const DPt T0 = dperp(L.u[i]) + rng.uniform(-1.2, 1.2) * L.u[i];
      const DPt T = (1.0 / dnorm(T0)) * T0;
      const double len = std::min(dnorm(to_d(isub(L.V[ip], L.V[i]))), dnorm(to_d(isub(L.V[i], L.V[im]))));
      double h = rng.uniform(0.2, 0.45) * len;
      for (int t = 0; t < 60; ++t, h *= 0.5) {
        const IPt d = snap(h * T);
        if (d.x == 0 && d.y == 0) break;
        if (in_sector(L, i, iadd(L.V[i], d)) && in_sector(L, im, isub(L.V[i], d))) {
          D[i] = d;
          break;
        }
      }
      if (p.rational) omega[i] = random_weight(rng);
    };
    auto make = [&](std::size_t i) {
      const std::size_t ip = (i + 1) % N;
      LCurve& c = cs[i];
      c.poles.assign(n + 1, IPt{});
      c.poles[0] = L.V[i];
      c.poles[1] = iadd(L.V[i], D[i]);
      c.poles[n - 1] = isub(L.V[ip], D[ip]);
      c.poles[n] = L.V[ip];
      if (n >= 4) loop_inner(rng, L, i, n, 2, n - 2, 0, 0, c.poles);
      c.weights.clear();
      if (p.rational) {
        assign_weights(rng, c);
        c.weights[1] = omega[i];
        c.weights[n - 1] = omega[ip];
      }
      c.id = "B." + std::to_string(i);
    };
    for (std::size_t i = 0; i < N; ++i) handle(i);
    for (std::size_t i = 0; i < N; ++i) make(i);
    for (int round = 0; round < 30; ++round) {
      InputCheckResult r;
      if (prove(to_curve_set(cs, p.unit, DomainMode::closed), &r))
        return finish(std::move(cs), p, DomainMode::closed, rejections, r);
      ++rejections;
      std::set<std::size_t> verts, curves;
      for (long i : offending(r)) {
        verts.insert(std::size_t(i));
        verts.insert((std::size_t(i) + 1) % N);
      }
      for (std::size_t v : verts) {
        handle(v);
        curves.insert(v);
        curves.insert((v + N - 1) % N);
      }
      for (std::size_t i : curves) make(i);
    }
  }
  budget_exhausted("B");
}

// ------------------------------------------------------------------ C
namespace {
/// Uniform grid over curve bounding boxes (lattice units) for neighbour queries.
struct BoxGrid {
  double cell;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
  std::vector<std::array<std::int64_t, 4>> boxes;
  static std::array<std::int64_t, 4> box_of(const std::vector<IPt>& ps) {
    std::array<std::int64_t, 4> b{ps[0].x, ps[0].y, ps[0].x, ps[0].y};
    for (const auto& q : ps) {
      b[0] = std::min(b[0], q.x);
      b[1] = std::min(b[1], q.y);
      b[2] = std::max(b[2], q.x);
      b[3] = std::max(b[3], q.y);
    }
    return b;
  }
  std::int64_t key(std::int64_t i, std::int64_t j) const { return i * 1000003 + j; }
  template <class F> void for_cells(const std::array<std::int64_t, 4>& b, F f) const {
    for (std::int64_t i = std::int64_t(double(b[0]) / cell); i <= std::int64_t(double(b[2]) / cell); ++i)
      for (std::int64_t j = std::int64_t(double(b[1]) / cell); j <= std::int64_t(double(b[3]) / cell); ++j) f(key(i, j));
  }
  void insert(const std::vector<IPt>& ps) {
    const auto b = box_of(ps);
    const std::size_t id = boxes.size();
    boxes.push_back(b);
    for_cells(b, [&](std::int64_t k) { cells[k].push_back(id); });
  }
  std::vector<std::size_t> query(const std::vector<IPt>& ps) const {
    auto b = box_of(ps);
    for (int k = 0; k < 2; ++k) b[k] -= 1;
    for (int k = 2; k < 4; ++k) b[k] += 1;
    std::vector<std::size_t> out;
    for_cells(b, [&](std::int64_t k) {
      auto it = cells.find(k);
      if (it == cells.end()) return;
      for (std::size_t id : it->second) {
        const auto& o = boxes[id];
        if (o[0] <= b[2] && b[0] <= o[2] && o[1] <= b[3] && b[1] <= o[3]) out.push_back(id);
      }
    });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
};
}  // namespace

Instance generate_C(Rng& rng, const RandomParams& p) {
  const int n = p.degree;
  const std::size_t N = p.curves;
  const double scale = std::sqrt(double(N) / 100.0);
  const double W = std::max(1.0, std::nearbyint(double(kLattice) * std::max(scale, 0.5)));
  const double H = std::nearbyint(0.75 * W);
  const double base_len = double(kLattice);
  std::vector<LCurve> cs;
  std::vector<std::vector<DPt>> shapes;  // unsnapped, for near-tangent copies
  BoxGrid grid{0.2 * base_len, {}, {}};
  std::size_t rejections = 0, attempts = 0;
  while (cs.size() < N) {
    if (++attempts > 200 * N + 1000) budget_exhausted("C");
    std::vector<DPt> shape;
    if (!cs.empty() && rng.chance(0.12)) {
      // Near-tangent neighbour: a translated copy of an existing curve, offset
      // along its chord normal by 0.4%..2% of its chord length.
      const auto& src = shapes[std::size_t(rng.below(shapes.size()))];
      const DPt d = src.back() - src.front();
      const DPt off = (rng.uniform(0.004, 0.02) * (rng.chance(0.5) ? 1.0 : -1.0)) * dperp(d);
      const DPt along = rng.uniform(-0.2, 0.2) * d;
      for (const auto& q : src) shape.push_back(q + off + along);
    } else {
      const double len = rng.uniform(0.04, 0.12) * base_len;
      const DPt ctr{rng.uniform(0, W), rng.uniform(0, H)};
      const DPt dir = unit_dir(rng.uniform(0, 2 * kPi));
      shape = chord_curve(rng, ctr - (0.5 * len) * dir, ctr + (0.5 * len) * dir, n, random_shape(rng, 0.15));
    }
    LCurve c;
    c.poles = snap_all(shape);
    bool inside = true;
    for (const auto& q : c.poles) inside = inside && q.x >= 0 && q.y >= 0 && double(q.x) <= W && double(q.y) <= H;
    if (!inside || c.poles.front() == c.poles.back()) continue;
    if (p.rational) assign_weights(rng, c);
    c.id = "C." + std::to_string(cs.size());
    // Local proof: the candidate with every accepted curve whose box meets its box.
    std::vector<LCurve> local{c};
    for (std::size_t id : grid.query(c.poles)) local.push_back(cs[id]);
    if (!prove(to_curve_set(local, p.unit, DomainMode::bbox))) {
      ++rejections;
      continue;
    }
    grid.insert(c.poles);
    cs.push_back(std::move(c));
    shapes.push_back(std::move(shape));
  }
  InputCheckResult r;
  if (!prove(to_curve_set(cs, p.unit, DomainMode::bbox), &r))
    throw std::runtime_error("generator C: locally proven curves failed the global proof");
  return finish(std::move(cs), p, DomainMode::bbox, rejections, r);
}

// ------------------------------------------------------------------ D
namespace {

/// A curve in homogeneous double form (w x, w y, w) for intersection finding.
using H3 = std::array<double, 3>;
using HCurve = std::vector<H3>;

HCurve to_h(const LCurve& c) {
  HCurve h;
  for (std::size_t i = 0; i < c.poles.size(); ++i) {
    const double w = c.weights.empty() ? 1.0 : c.weights[i].get_d();
    h.push_back({w * double(c.poles[i].x), w * double(c.poles[i].y), w});
  }
  return h;
}
void hsplit(const HCurve& c, double t, HCurve* left, HCurve* right) {
  const std::size_t m = c.size();
  HCurve w = c;
  left->assign(m, H3{});
  right->assign(m, H3{});
  for (std::size_t r = 0; r < m; ++r) {
    (*left)[r] = w[0];
    (*right)[m - 1 - r] = w[m - 1 - r];
    for (std::size_t i = 0; i + 1 < m - r; ++i)
      for (int k = 0; k < 3; ++k) w[i][k] = (1 - t) * w[i][k] + t * w[i + 1][k];
  }
}
/// Point and derivative at t.
DPt heval(const HCurve& c, double t, DPt* deriv) {
  HCurve w = c;
  const std::size_t n = c.size() - 1;
  H3 a{}, b{};
  for (std::size_t r = n; r > 0; --r) {
    if (r == 1) {
      a = w[0];
      b = w[1];
    }
    for (std::size_t i = 0; i < r; ++i)
      for (int k = 0; k < 3; ++k) w[i][k] = (1 - t) * w[i][k] + t * w[i + 1][k];
  }
  const H3 P = w[0];
  H3 dP{};
  for (int k = 0; k < 3; ++k) dP[k] = double(n) * (b[k] - a[k]);
  const DPt e{P[0] / P[2], P[1] / P[2]};
  if (deriv) *deriv = {(dP[0] * P[2] - P[0] * dP[2]) / (P[2] * P[2]), (dP[1] * P[2] - P[1] * dP[2]) / (P[2] * P[2])};
  return e;
}
std::array<double, 4> hbox(const HCurve& c) {
  std::array<double, 4> b{HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& q : c) {
    const double x = q[0] / q[2], y = q[1] / q[2];
    b[0] = std::min(b[0], x);
    b[1] = std::min(b[1], y);
    b[2] = std::max(b[2], x);
    b[3] = std::max(b[3], y);
  }
  return b;
}

struct Leaf {
  double t, s;
};
/// Subdivision search for parameter pairs where the curves come within the
/// leaf size. Returns false when the leaf budget is exceeded (overlap or
/// tangency: the candidate is then rejected).
bool find_leaves(const HCurve& A, double a0, double a1, const HCurve& B, double b0, double b1, int depth,
                 std::vector<Leaf>& out) {
  const auto ba = hbox(A), bb = hbox(B);
  if (ba[2] < bb[0] || bb[2] < ba[0] || ba[3] < bb[1] || bb[3] < ba[1]) return true;
  const double sa = std::max(ba[2] - ba[0], ba[3] - ba[1]), sb = std::max(bb[2] - bb[0], bb[3] - bb[1]);
  if ((sa < 1.0 && sb < 1.0) || depth > 80) {
    out.push_back({(a0 + a1) / 2, (b0 + b1) / 2});
    return out.size() < 4000;
  }
  HCurve l, r;
  if (sa >= sb) {
    hsplit(A, 0.5, &l, &r);
    const double m = (a0 + a1) / 2;
    return find_leaves(l, a0, m, B, b0, b1, depth + 1, out) && find_leaves(r, m, a1, B, b0, b1, depth + 1, out);
  }
  hsplit(B, 0.5, &l, &r);
  const double m = (b0 + b1) / 2;
  return find_leaves(A, a0, a1, l, b0, m, depth + 1, out) && find_leaves(A, a0, a1, r, m, b1, depth + 1, out);
}

struct Crossing {
  std::size_t a, b;  ///< base curves (a < b)
  double ta, tb;
  IPt S;             ///< the shared split point
};

/// Transversal crossings of A and B (Newton-refined), or false when the pair
/// is unsuitable: tangential contact, crossings too close to each other or to
/// an end, or a crossing angle below ~1.1 degrees.
bool crossings(const HCurve& A, const HCurve& B, std::vector<std::pair<double, double>>& out) {
  std::vector<Leaf> leaves;
  if (!find_leaves(A, 0, 1, B, 0, 1, 0, leaves)) return false;
  std::sort(leaves.begin(), leaves.end(), [](const Leaf& x, const Leaf& y) { return x.t < y.t || (x.t == y.t && x.s < y.s); });
  out.clear();
  std::vector<char> used(leaves.size(), 0);
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    if (used[i]) continue;
    double t = leaves[i].t, s = leaves[i].s;
    for (int it = 0; it < 40; ++it) {
      DPt da, db;
      const DPt pa = heval(A, t, &da), pb = heval(B, s, &db);
      const DPt F = pa - pb;
      const double det = -dcross(da, db);  // J = [da, -db]
      if (det == 0) return false;
      // Solve [da, -db] (dt, ds)^T = F by Cramer's rule.
      const double dt = (F.y * db.x - F.x * db.y) / det;
      const double ds = (da.x * F.y - da.y * F.x) / det;
      t -= dt;
      s -= ds;
      if (!(t > -0.5 && t < 1.5 && s > -0.5 && s < 1.5)) return false;
      if (std::abs(dt) < 1e-15 && std::abs(ds) < 1e-15) break;
    }
    DPt da, db;
    const DPt F = heval(A, t, &da) - heval(B, s, &db);
    if (dnorm(F) > 1e-3) return false;
    if (std::abs(dcross(da, db)) < 0.02 * dnorm(da) * dnorm(db)) return false;
    for (std::size_t j = i; j < leaves.size(); ++j)
      if (std::abs(leaves[j].t - t) < 1e-3 && std::abs(leaves[j].s - s) < 1e-3) used[j] = 1;
    if (t < 0 || t > 1 || s < 0 || s > 1) continue;  // a leaf near, not at, the curves' parameter range
    bool dup = false;
    for (auto& o : out) dup = dup || (std::abs(o.first - t) < 1e-7 && std::abs(o.second - s) < 1e-7);
    if (!dup) out.push_back({t, s});
  }
  return true;
}

}  // namespace

Instance generate_D(Rng& rng, const RandomParams& p) {
  const int n = p.degree;
  const double N = double(p.curves);
  const double L = double(kLattice);
  const double min_gap_t = 0.01, min_end_t = 0.02, min_dist = L / 512;
  std::size_t rejections = 0;
  std::vector<LCurve> base;
  std::vector<HCurve> hb;
  std::vector<char> alive;
  std::vector<std::vector<DPt>> shapes;
  std::vector<Crossing> xs;  // of live curves
  auto pieces_of = [&](const std::vector<Crossing>& cr) {
    std::size_t live = 0;
    for (char a : alive) live += a ? 1 : 0;
    return live + 2 * cr.size();
  };
  // The crossing constraints on cr = (crossings already accepted, which
  // satisfy them) + cr[first..]: per curve, parameters away from the ends and
  // from each other; split points apart. Only constraints that involve a new
  // crossing can fail, so only those are checked (linear in |cr|, not
  // quadratic: the difference between seconds and minutes at 10,000 pieces).
  auto params_ok = [&](const std::vector<Crossing>& cr, std::size_t first) {
    std::set<std::size_t> touched;
    for (std::size_t i = first; i < cr.size(); ++i) touched.insert(cr[i].a), touched.insert(cr[i].b);
    std::map<std::size_t, std::vector<double>> ts;
    for (const auto& c : cr) {
      if (touched.count(c.a)) ts[c.a].push_back(c.ta);
      if (touched.count(c.b)) ts[c.b].push_back(c.tb);
    }
    for (auto& [k, v] : ts) {
      std::sort(v.begin(), v.end());
      if (v.front() < min_end_t || v.back() > 1 - min_end_t) return false;
      for (std::size_t i = 1; i < v.size(); ++i)
        if (v[i] - v[i - 1] < min_gap_t) return false;
    }
    for (std::size_t i = first; i < cr.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (dnorm(to_d(isub(cr[i].S, cr[j].S))) < min_dist) return false;
    return true;
  };
  const double len_scale = N > 2000 ? std::sqrt(2000 / N) : 1.0;
  std::size_t attempts = 0, since_progress = 0;
  for (;;) {
    if (++attempts > 200 * std::size_t(N) + 5000) budget_exhausted("D");
    const std::size_t P = pieces_of(xs);
    // Stop at 95% of the target, or at 90% when candidates keep overshooting.
    if (double(P) >= 0.95 * N || (double(P) >= 0.9 * N && since_progress > 200)) {
      since_progress = 0;
      // Build the pieces and prove the network.
      std::vector<LCurve> pieces;
      std::vector<std::size_t> owner;
      std::map<std::size_t, std::vector<std::pair<double, IPt>>> splits;
      for (const auto& c : xs) {
        splits[c.a].push_back({c.ta, c.S});
        splits[c.b].push_back({c.tb, c.S});
      }
      for (std::size_t i = 0; i < base.size(); ++i) {
        if (!alive[i]) continue;
        auto sp = splits[i];
        std::sort(sp.begin(), sp.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        std::vector<double> ts{0.0};
        std::vector<IPt> ends{base[i].poles.front()};
        for (const auto& [t, S] : sp) {
          ts.push_back(t);
          ends.push_back(S);
        }
        ts.push_back(1.0);
        ends.push_back(base[i].poles.back());
        for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
          HCurve l, r, mid = hb[i];
          if (ts[k] > 0) {
            hsplit(mid, ts[k], &l, &r);
            mid = r;
          }
          if (ts[k + 1] < 1) {
            hsplit(mid, (ts[k + 1] - ts[k]) / (1 - ts[k]), &l, &r);
            mid = l;
          }
          LCurve pc;
          pc.id = "D." + std::to_string(i) + "." + std::to_string(k);
          for (const auto& q : mid) pc.poles.push_back(snap({q[0] / q[2], q[1] / q[2]}));
          pc.poles.front() = ends[k];
          pc.poles.back() = ends[k + 1];
          if (!base[i].weights.empty())
            for (const auto& q : mid) pc.weights.push_back(snap_weight(q[2] / mid[0][2]));
          pieces.push_back(std::move(pc));
          owner.push_back(i);
        }
      }
      InputCheckResult r;
      if (prove(to_curve_set(pieces, p.unit, DomainMode::bbox), &r))
        return finish(std::move(pieces), p, DomainMode::bbox, rejections, r);
      ++rejections;
      // Drop the most recently added base curve of each violation.
      std::set<std::size_t> drop;
      for (const auto& v : r.violations) {
        std::size_t o = owner[std::size_t(v.curve_a)];
        if (v.curve_b >= 0) o = std::max(o, owner[std::size_t(v.curve_b)]);
        drop.insert(o);
      }
      for (std::size_t d : drop) alive[d] = 0;
      std::vector<Crossing> keep;
      for (const auto& c : xs)
        if (alive[c.a] && alive[c.b]) keep.push_back(c);
      xs = std::move(keep);
      continue;
    }
    // A candidate base curve: random, or (1 in 10) a near-parallel copy of a live one.
    std::vector<DPt> shape;
    std::vector<std::size_t> live_ids;
    for (std::size_t i = 0; i < base.size(); ++i)
      if (alive[i]) live_ids.push_back(i);
    if (!live_ids.empty() && rng.chance(0.1)) {
      const auto& src = shapes[live_ids[std::size_t(rng.below(live_ids.size()))]];
      const DPt d = src.back() - src.front();
      const DPt off = (rng.uniform(0.005, 0.02) * (rng.chance(0.5) ? 1.0 : -1.0)) * dperp(d);
      const DPt along = rng.uniform(-0.3, 0.3) * d;
      for (const auto& q : src) shape.push_back(q + off + along);
    } else {
      // Shorter curves (fewer crossings) as the piece count nears the target.
      // Beyond 2,000 pieces lengths shrink with 1/sqrt(N), so that a new curve
      // meets about as many others as at 2,000: otherwise nearly every long
      // candidate violates the crossing spacing and generation time explodes
      // (measured: 8,000 pieces took 72 s, almost all in rejected candidates).
      const double len = (double(P) < 0.6 * N ? rng.uniform(0.15, 0.5) : rng.uniform(0.05, 0.3)) * L * len_scale;
      const DPt ctr{rng.uniform(0.2, 0.8) * L, rng.uniform(0.2, 0.8) * L};
      const DPt dir = unit_dir(rng.uniform(0, 2 * kPi));
      shape = chord_curve(rng, ctr - (0.5 * len) * dir, ctr + (0.5 * len) * dir, n, random_shape(rng, 0.1));
    }
    LCurve c;
    c.poles = snap_all(shape);
    bool inside = true;
    for (const auto& q : c.poles) inside = inside && q.x >= 0 && q.y >= 0 && q.x <= kLattice && q.y <= kLattice;
    ++since_progress;
    if (!inside || c.poles.front() == c.poles.back()) continue;
    if (p.rational) assign_weights(rng, c);
    c.id = "D.base";
    if (!prove(to_curve_set({c}, p.unit, DomainMode::bbox))) {  // regular, no self-intersection
      ++rejections;
      continue;
    }
    const HCurve h = to_h(c);
    std::vector<Crossing> cand = xs;
    bool ok = true;
    const std::size_t id = base.size();
    for (std::size_t j : live_ids) {
      std::vector<std::pair<double, double>> ts;
      if (!crossings(hb[j], h, ts)) {
        ok = false;
        break;
      }
      for (const auto& [tj, tc] : ts) cand.push_back({j, id, tj, tc, snap(heval(hb[j], tj, nullptr))});
    }
    if (!ok || !params_ok(cand, xs.size())) continue;
    const std::size_t newP = P + 1 + 2 * (cand.size() - xs.size());
    if (double(newP) > 1.1 * N) continue;
    base.push_back(std::move(c));
    hb.push_back(h);
    alive.push_back(1);
    shapes.push_back(std::move(shape));
    xs = std::move(cand);
    since_progress = 0;
  }
}

}  // namespace bguard::gen
