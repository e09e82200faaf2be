// The papers' figures as named instances. Coordinates are exact rationals
// (Pythagorean points for the exact circles of RBG Fig. 8), integers, or
// doubles from IEEE basic operations (detmath.hpp) rounded to a dyadic grid.
#include "datasets_gen/named.hpp"

#include <cmath>

#include "datasets_gen/detmath.hpp"
#include "datasets_gen/lattice.hpp"

namespace bguard::gen {

namespace {

Rational Q(long p, long q = 1) {
  Rational r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}
Rational D(double v) { return rational_from_double(v); }
/// v rounded to the dyadic grid 2^-bits (an exact double).
Rational grid(double v, int bits) {
  return Rational(mpz_class(long(std::llround(std::ldexp(v, bits)))), mpz_class(1) << bits);
}

InputCurve curve(std::string id, std::vector<Vec2<Rational>> poles, std::vector<Rational> w = {},
                 CurveRole role = CurveRole::boundary) {
  InputCurve c;
  c.id = std::move(id);
  c.role = role;
  c.poles = std::move(poles);
  for (auto& p : c.poles) {
    p.x.canonicalize();
    p.y.canonicalize();
  }
  c.weights = std::move(w);
  return c;
}
CurveSet make_set(std::vector<InputCurve> cs, DomainMode m) {
  CurveSet s;
  s.format = "bguard-curves";
  s.domain = m;
  s.curves = std::move(cs);
  return s;
}
Vec2<Rational> P(const Rational& x, const Rational& y) { return {x, y}; }

/// An exact circle of radius r (a multiple of 300 keeps every point integral
/// for integral centres) about (cx, cy) as four rational quadratics,
/// counter-clockwise: arcs of 2*beta, 2*gamma, 2*beta, 2*gamma with
/// e^{i beta} = (3/5, 4/5), e^{i gamma} = (4/5, 3/5), beta + gamma = 90 deg;
/// the middle weight of an arc of angle 2*delta is cos(delta) (3/5 or 4/5), its
/// middle point the tangent intersection e^{i mid} / cos(delta).
/// sx, sy scale the axes (an ellipse, still exact).
std::vector<InputCurve> exact_circle(const std::string& id, const Rational& cx, const Rational& cy, const Rational& r,
                                     const Rational& sx = 1, const Rational& sy = 1) {
  const Rational E[4][2] = {{Q(1), Q(0)}, {Q(-7, 25), Q(24, 25)}, {Q(-1), Q(0)}, {Q(7, 25), Q(-24, 25)}};
  const Rational M[4][2] = {{Q(1), Q(4, 3)}, {Q(-1), Q(3, 4)}, {Q(-1), Q(-4, 3)}, {Q(1), Q(-3, 4)}};
  const Rational w[4] = {Q(3, 5), Q(4, 5), Q(3, 5), Q(4, 5)};
  std::vector<InputCurve> out;
  auto pt = [&](const Rational* v) { return P(cx + sx * r * v[0], cy + sy * r * v[1]); };
  for (int k = 0; k < 4; ++k)
    out.push_back(curve(id + "." + std::to_string(k), {pt(E[k]), pt(M[k]), pt(E[(k + 1) % 4])}, {Q(1), w[k], Q(1)}));
  return out;
}

// ------------------------------------------------------------------ RBG
std::vector<NamedInstance> rbg_fig7() {
  // RBG Fig. 7: the cubic (0,0), (1,1), (2,-1), (3,0) with five weight vectors
  // (the figure's columns vary the auxiliary point o, a meshing choice).
  const std::vector<std::vector<Rational>> ws = {
      {Q(1), Q(1), Q(1), Q(1)}, {Q(1), Q(1, 2), Q(1, 2), Q(1)}, {Q(1), Q(2), Q(2), Q(1)},
      {Q(1), Q(1), Q(1, 2), Q(1)}, {Q(1), Q(1), Q(2), Q(1)}};
  const char* tags[] = {"w1111", "w1hh1", "w1221", "w11h1", "w1121"};
  std::vector<NamedInstance> out;
  for (int k = 0; k < 5; ++k) {
    std::vector<Rational> w = ws[k];
    if (k == 0) w.clear();
    out.push_back({std::string("rbg-fig7_") + tags[k],
                   make_set({curve("c", {P(0, 0), P(1, 1), P(2, -1), P(3, 0)}, w)}, DomainMode::bbox)});
  }
  return out;
}

std::vector<NamedInstance> rbg_fig8() {
  // RBG Fig. 8: the region between an ellipse (semi-axes 3 and 2) and a circle
  // of radius 1 inside it: eight exact rational quadratics, a closed domain
  // with one hole.
  std::vector<InputCurve> cs = exact_circle("ellipse", 0, 0, 1, 3, 2);
  for (auto& c : exact_circle("circle", 0, 0, 1)) cs.push_back(std::move(c));
  return {{"rbg-fig8", make_set(std::move(cs), DomainMode::closed)}};
}

std::vector<NamedInstance> rbg_fig9_spiral() {
  // RBG Fig. 9 left: a Fibonacci (golden) spiral of 13 quarter circles with
  // radii 1, 1, 2, 3, ..., 233; consecutive arcs are tangent (centre moves
  // along the shared radius). Quarter circle: middle point at the square's
  // corner, weight cos(45 deg), here the double nearest sqrt(1/2) (so the arcs
  // are conics within 1e-16 of circles).
  const Rational w = D(std::sqrt(0.5));
  long F[13] = {1, 1};
  for (int k = 2; k < 13; ++k) F[k] = F[k - 1] + F[k - 2];
  const long ux[4] = {1, 0, -1, 0}, uy[4] = {0, 1, 0, -1};
  long cx = 0, cy = 0;
  std::vector<InputCurve> cs;
  for (int k = 0; k < 13; ++k) {
    const int a = k % 4, b = (k + 1) % 4;
    const long r = F[k];
    const long sx = cx + r * ux[a], sy = cy + r * uy[a];
    const long ex = cx + r * ux[b], ey = cy + r * uy[b];
    const long mx = cx + r * (ux[a] + ux[b]), my = cy + r * (uy[a] + uy[b]);
    cs.push_back(curve("arc" + std::to_string(k), {P(sx, sy), P(mx, my), P(ex, ey)}, {Q(1), w, Q(1)}));
    if (k + 1 < 13) {
      cx += (r - F[k + 1]) * ux[b];
      cy += (r - F[k + 1]) * uy[b];
    }
  }
  return {{"rbg-fig9-spiral", make_set(std::move(cs), DomainMode::bbox)}};
}

std::vector<NamedInstance> rbg_fig9_gear() {
  // RBG Fig. 9 right: a gear-like part. Outline: 120 teeth, each of four
  // rational quadratics (root arc, rising flank, tip arc, falling flank);
  // neighbouring flanks run close to each other (narrow tooth gaps). Inside:
  // an exact circular bore and twelve exact circular holes with narrow webs
  // between them. 480 + 4 + 48 = 532 curves, integer lattice coordinates.
  const int T = 120;
  const double Rr = 1048576.0, Rt = 1130000.0;
  const double pitch = 2 * kPi / T;
  std::vector<InputCurve> cs;
  auto at = [](double r, double a) {
    const DPt u = unit_dir(a);
    return snap(r * u);
  };
  auto toq = [](IPt p) { return P(Rational(mpz_class(long(p.x))), Rational(mpz_class(long(p.y)))); };
  auto arc = [&](const std::string& id, double r, double a0, double a1) {
    const double half = (a1 - a0) / 2, c = det_cos(half);
    cs.push_back(curve(id, {toq(at(r, a0)), toq(at(r / c, a0 + half)), toq(at(r, a1))}, {Q(1), D(c), Q(1)}));
  };
  auto flank = [&](const std::string& id, double r0, double a0, double r1, double a1) {
    const IPt p0 = at(r0, a0), p1 = at(r1, a1);
    const DPt m = 0.5 * (to_d(p0) + to_d(p1));
    const DPt d = to_d(isub(p1, p0));
    // Bulge toward the tooth (to the left of the counter-clockwise outline
    // direction on both flanks), weight 2.
    const IPt mid = snap(m + 0.08 * dperp(d));
    cs.push_back(curve(id, {toq(p0), toq(mid), toq(p1)}, {Q(1), Q(2), Q(1)}));
  };
  for (int k = 0; k < T; ++k) {
    const double t0 = pitch * k;
    const std::string s = "tooth" + std::to_string(k);
    arc(s + ".root", Rr, t0, t0 + 0.16 * pitch);
    flank(s + ".rise", Rr, t0 + 0.16 * pitch, Rt, t0 + 0.3 * pitch);
    arc(s + ".tip", Rt, t0 + 0.3 * pitch, t0 + 0.86 * pitch);
    flank(s + ".fall", Rt, t0 + 0.86 * pitch, Rr, t0 + pitch);
  }
  // The last falling flank must end exactly at the first root point.
  cs.back().poles.back() = cs.front().poles.front();
  for (auto& c : exact_circle("bore", 0, 0, 300000)) cs.push_back(std::move(c));
  for (int h = 0; h < 12; ++h) {
    const IPt c = at(650000.0, 2 * kPi * h / 12);
    for (auto& cc : exact_circle("hole" + std::to_string(h), long(c.x), long(c.y), 150000)) cs.push_back(std::move(cc));
  }
  return {{"rbg-fig9-gear", make_set(std::move(cs), DomainMode::closed)}};
}

std::vector<NamedInstance> rbg_fig10() {
  // RBG Fig. 10: seven consecutive cubics with the same zig-zag control
  // polygon (0,0), (1,1), (2,-1), (3,0) (shifted by 3 each) and inner weights
  // 1e-3, 1e-2, ..., 1e3 (exact decimals).
  std::vector<InputCurve> cs;
  const Rational w[7] = {Q(1, 1000), Q(1, 100), Q(1, 10), Q(1), Q(10), Q(100), Q(1000)};
  for (int k = 0; k < 7; ++k) {
    const long x = 3 * k;
    std::vector<Rational> ws = {Q(1), w[k], w[k], Q(1)};
    if (k == 3) ws.clear();
    cs.push_back(curve("zigzag" + std::to_string(k), {P(x, 0), P(x + 1, 1), P(x + 2, -1), P(x + 3, 0)}, ws));
  }
  return {{"rbg-fig10", make_set(std::move(cs), DomainMode::bbox)}};
}

// ------------------------------------------------------------------ BG
std::vector<NamedInstance> bg_fig15() {
  // BG Fig. 15: one degree-10 curve, control points on an Archimedean spiral
  // (radius 1 + i/2 at angle 0.8 i), rounded to 1/1000 (as the test fixture
  // tests/fixtures/decic.json; our cos/sin are deterministic, detmath.hpp).
  std::vector<Vec2<Rational>> poles;
  for (int i = 0; i <= 10; ++i) {
    const double r = 1 + 0.5 * i;
    double s, c;
    det_sincos(0.8 * i, &s, &c);
    poles.push_back(P(Q(std::lround(r * c * 1000), 1000), Q(std::lround(r * s * 1000), 1000)));
  }
  return {{"bg-fig15", make_set({curve("decic", poles)}, DomainMode::bbox)}};
}

std::vector<NamedInstance> bg_fig16() {
  // BG Fig. 16: 411 cubics on three interleaved Archimedean spiral arms
  // r = t + offset (offsets 1, 1 + 2pi/3, 1 + 2pi/3 + 0.12: the last two
  // arms leave a narrow passage of radial width 0.12), 5.5 turns, each arm
  // cut into 137 cubic Hermite pieces. Points on the 2^-20 grid; consecutive
  // pieces share their end point exactly (tangents agree up to the rounding).
  std::vector<InputCurve> cs;
  const double turns = 5.5 * 2 * kPi;
  const double offsets[3] = {1.0, 1.0 + 2 * kPi / 3, 1.0 + 2 * kPi / 3 + 0.12};
  for (int a = 0; a < 3; ++a) {
    const int count = 137;
    auto f = [&](double t, DPt* d) {
      double s, c;
      det_sincos(t, &s, &c);
      const double r = t + offsets[a];
      *d = {c - r * s, s + r * c};
      return DPt{r * c, r * s};
    };
    auto g = [](DPt p) { return P(grid(p.x, 20), grid(p.y, 20)); };
    for (int i = 0; i < count; ++i) {
      const double t0 = turns * i / count, t1 = turns * (i + 1) / count, h = (t1 - t0) / 3;
      DPt d0, d1;
      const DPt p0 = f(t0, &d0), p1 = f(t1, &d1);
      cs.push_back(curve("arm" + std::to_string(a) + "." + std::to_string(i),
                         {g(p0), g(p0 + h * d0), g(p1 - h * d1), g(p1)}));
    }
  }
  return {{"bg-fig16", make_set(std::move(cs), DomainMode::bbox)}};
}

std::vector<NamedInstance> bg_fig17() {
  // BG Fig. 17: boundary, interface and feature curves with branch points and
  // a hole, closed domain (same shapes as tests/fixtures/network17.json).
  using R = CurveRole;
  auto c = [](const char* id, R role, std::vector<std::pair<double, double>> p) {
    std::vector<Vec2<Rational>> poles;
    for (auto [x, y] : p) poles.push_back(P(D(x), D(y)));
    return curve(id, poles, {}, role);
  };
  std::vector<InputCurve> cs = {
      c("outer.bottom", R::boundary, {{0, 0}, {4, -1}, {7, 1}, {10, 0}}),
      c("outer.right", R::boundary, {{10, 0}, {11, 3}, {9, 5}, {10, 8}}),
      c("outer.top", R::boundary, {{10, 8}, {7, 9}, {3, 7}, {0, 8}}),
      c("outer.left", R::boundary, {{0, 8}, {-1, 5}, {1, 3}, {0, 0}}),
      c("hole.a", R::boundary, {{2, 5}, {2, 4}, {3.5, 4.5}, {3.5, 5.5}}),
      c("hole.b", R::boundary, {{3.5, 5.5}, {3.5, 6.5}, {2.5, 7}, {2, 6.5}}),
      c("hole.c", R::boundary, {{2, 6.5}, {1.5, 6}, {2, 6}, {2, 5}}),
      c("interface.1", R::interface, {{0, 0}, {2, 1}, {3, 3}, {5, 4}}),
      c("interface.2", R::interface, {{5, 4}, {7, 5}, {8, 6}, {10, 8}}),
      c("feature.branch", R::feature, {{5, 4}, {6, 3}, {7, 3.5}, {8, 2}}),
      c("feature.free", R::feature, {{6, 6.8}, {6.5, 7.2}, {7, 6.6}, {7.5, 7}}),
  };
  return {{"bg-fig17", make_set(std::move(cs), DomainMode::closed)}};
}

std::vector<NamedInstance> bg_fig3() {
  // BG Fig. 3 / 18: curved triangles with no regular map of their own order
  // (order 2: det J < 0 inside although the corner Jacobians are positive;
  // order 3: an S-shaped edge). Same shapes as tests/fixtures/fig3_*.json.
  CurveSet q = make_set({curve("ab", {P(0, 0), P(Q(18, 5), Q(-3, 10)), P(4, 0)}),
                         curve("bc", {P(4, 0), P(Q(67, 20), Q(-2, 5)), P(2, 3)}),
                         curve("ca", {P(2, 3), P(Q(17, 10), Q(16, 5)), P(0, 0)})},
                        DomainMode::closed);
  CurveSet c = make_set({curve("ab", {P(0, 0), P(3, 3), P(1, -2), P(4, 0)}),
                         curve("bc", {P(4, 0), P(Q(7, 2), Q(3, 2)), P(Q(5, 2), Q(5, 2)), P(2, 3)}),
                         curve("ca", {P(2, 3), P(Q(3, 2), Q(5, 2)), P(Q(1, 2), Q(3, 2)), P(0, 0)})},
                        DomainMode::closed);
  return {{"bg-fig3_quadratic", std::move(q)}, {"bg-fig3_cubic", std::move(c)}};
}

std::vector<NamedInstance> bg_fig19() {
  // BG Fig. 19: two cubics from the origin forming a corner of 1e-30 degrees
  // (at the origin, where doubles keep their relative precision; same shapes
  // as tests/fixtures/corner1e30.json). tan(1e-30 deg) equals the angle in
  // radians to double precision.
  const double theta = kPi / 180.0 * 1e-30;
  CurveSet s = make_set(
      {curve("flat", {P(0, 0), P(D(1.0 / 3), 0), P(D(2.0 / 3), D(-0.1)), P(1, 0)}),
       curve("steep", {P(0, 0), P(D(1.0 / 3), D(theta / 3)), P(D(2.0 / 3), D(0.3)), P(1, D(0.5))})},
      DomainMode::bbox);
  return {{"bg-fig19", std::move(s)}};
}

}  // namespace

std::vector<NamedInstance> named_instances(const std::string& name) {
  if (name == "rbg-fig7") return rbg_fig7();
  if (name == "rbg-fig8") return rbg_fig8();
  if (name == "rbg-fig9-spiral") return rbg_fig9_spiral();
  if (name == "rbg-fig9-gear") return rbg_fig9_gear();
  if (name == "rbg-fig10") return rbg_fig10();
  if (name == "bg-fig15") return bg_fig15();
  if (name == "bg-fig16") return bg_fig16();
  if (name == "bg-fig17") return bg_fig17();
  if (name == "bg-fig3") return bg_fig3();
  if (name == "bg-fig19") return bg_fig19();
  return {};
}

}  // namespace bguard::gen
