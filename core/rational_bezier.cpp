#include "core/rational_bezier.hpp"

#include <algorithm>
#include <stdexcept>

namespace bguard {

namespace {
/// Weights as the x of a Poly so that core/bezier.hpp's routines apply.
Poly<Rational> as_poly(const std::vector<Rational>& w) {
  Poly<Rational> p;
  p.reserve(w.size());
  for (const auto& x : w) p.push_back({x, Rational(0)});
  return p;
}
std::vector<Rational> from_poly(const Poly<Rational>& p) {
  std::vector<Rational> w;
  w.reserve(p.size());
  for (const auto& v : p) w.push_back(v.x);
  return w;
}
}  // namespace

HomogeneousCurve homogeneous(const InputCurve& c) {
  HomogeneousCurve h;
  h.xy.reserve(c.poles.size());
  h.w.reserve(c.poles.size());
  for (std::size_t i = 0; i < c.poles.size(); ++i) {
    const Rational wi = c.weights.empty() ? Rational(1) : c.weights[i];
    h.xy.push_back({wi * c.poles[i].x, wi * c.poles[i].y});
    h.w.push_back(wi);
  }
  return h;
}

HomogeneousCurve elevate_to(const HomogeneousCurve& h, std::size_t degree) {
  return {elevate_to(h.xy, degree), from_poly(elevate_to(as_poly(h.w), degree))};
}

HomogeneousCurve restrict_to(const HomogeneousCurve& h, const Rational& t0, const Rational& t1) {
  return {restrict_to(h.xy, t0, t1), from_poly(restrict_to(as_poly(h.w), t0, t1))};
}

std::pair<HomogeneousCurve, HomogeneousCurve> bisect(const HomogeneousCurve& h) {
  auto [l, r] = bisect(h.xy);
  auto [lw, rw] = bisect(as_poly(h.w));
  return {HomogeneousCurve{std::move(l), from_poly(lw)}, HomogeneousCurve{std::move(r), from_poly(rw)}};
}

RationalPoly<Rational> unit_end_weight_form(const HomogeneousCurve& h) {
  const std::size_t n = h.degree();
  const Rational& a = h.w.back();   // f(0) = W(1)
  const Rational& b = h.w.front();  // f(1) = W(0)
  if (sgn(a) <= 0 || sgn(b) <= 0) throw std::invalid_argument("unit_end_weight_form: non-positive end weight");
  // Product with f = a (1 - t) + b t in the Bernstein basis of degree n + 1:
  //   g_k = (k / (n+1)) b h_{k-1} + ((n+1-k) / (n+1)) a h_k,
  // then divided by a b so that g_0 = g_{n+1} = 1 (in the weights).
  const Rational scale = 1 / (a * b);
  const Rational n1(static_cast<long>(n + 1));
  RationalPoly<Rational> out;
  out.p.resize(n + 2);
  out.w.resize(n + 2);
  for (std::size_t k = 0; k <= n + 1; ++k) {
    Vec2<Rational> xy(Rational(0), Rational(0));
    Rational w(0);
    if (k >= 1) {
      const Rational c = Rational(static_cast<long>(k)) / n1 * b;
      xy = xy + c * h.xy[k - 1];
      w += c * h.w[k - 1];
    }
    if (k <= n) {
      const Rational c = Rational(static_cast<long>(n + 1 - k)) / n1 * a;
      xy = xy + c * h.xy[k];
      w += c * h.w[k];
    }
    out.w[k] = w * scale;
    out.p[k] = Vec2<Rational>(xy.x / w, xy.y / w);
  }
  out.w.front() = 1;  // exactly 1 already; assigned so that no canonicalisation differs
  out.w.back() = 1;
  return out;
}

Poly<Rational> euclidean_points(const HomogeneousCurve& h) {
  Poly<Rational> p;
  p.reserve(h.xy.size());
  for (std::size_t i = 0; i < h.xy.size(); ++i) p.push_back({h.xy[i].x / h.w[i], h.xy[i].y / h.w[i]});
  return p;
}

RationalPoly<Rational> euclidean(const HomogeneousCurve& h) { return {euclidean_points(h), h.w}; }

HomogeneousCurve reversed(HomogeneousCurve h) {
  std::reverse(h.xy.begin(), h.xy.end());
  std::reverse(h.w.begin(), h.w.end());
  return h;
}

IntegralHomogeneousCurve integral(const HomogeneousCurve& h) {
  mpz_class l = 1;
  auto take = [&](const Rational& q) { mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), q.get_den_mpz_t()); };
  for (std::size_t i = 0; i < h.w.size(); ++i) take(h.xy[i].x), take(h.xy[i].y), take(h.w[i]);
  IntegralHomogeneousCurve g;
  auto scaled = [&](const Rational& q) { return mpz_class(q.get_num() * (l / q.get_den())); };
  for (std::size_t i = 0; i < h.w.size(); ++i) {
    g.x.push_back(scaled(h.xy[i].x));
    g.y.push_back(scaled(h.xy[i].y));
    g.w.push_back(scaled(h.w[i]));
  }
  return g;
}

namespace {
/// Shifts out the largest power of two that divides every number.
void drop_common_twos(IntegralHomogeneousCurve& h) {
  mp_bitcnt_t k = ~mp_bitcnt_t(0);
  for (const auto* v : {&h.x, &h.y, &h.w})
    for (const auto& z : *v)
      if (sgn(z) != 0) k = std::min(k, mpz_scan1(z.get_mpz_t(), 0));
  if (k == 0 || k == ~mp_bitcnt_t(0)) return;
  for (auto* v : {&h.x, &h.y, &h.w})
    for (auto& z : *v) mpz_fdiv_q_2exp(z.get_mpz_t(), z.get_mpz_t(), k);  // exact: 2^k divides z
}
/// De Casteljau at 1/2 with sums on one coordinate: after level j,
/// a[i] = sum_m C(j, m) p_{i+m}; the left half's point k is a_k[0] / 2^k,
/// the right half's point k is a_{n-k}[k] / 2^{n-k}; times 2^n both get the
/// factor 2^n: left_k = 2^{n-k} a_k[0], right_k = 2^k a_{n-k}[k].
void bisect_coordinate(const std::vector<mpz_class>& p, std::vector<mpz_class>& left, std::vector<mpz_class>& right) {
  const std::size_t n = p.size() - 1;
  std::vector<mpz_class> a = p;
  left.resize(n + 1);
  right.resize(n + 1);
  left[0] = a[0] << n;
  right[n] = a[n] << n;
  for (std::size_t j = 1; j <= n; ++j) {
    for (std::size_t i = 0; i + j <= n; ++i) a[i] += a[i + 1];
    left[j] = a[0] << (n - j);
    right[n - j] = a[n - j] << (n - j);
  }
}
}  // namespace

std::pair<IntegralHomogeneousCurve, IntegralHomogeneousCurve> bisect(const IntegralHomogeneousCurve& h) {
  IntegralHomogeneousCurve l, r;
  bisect_coordinate(h.x, l.x, r.x);
  bisect_coordinate(h.y, l.y, r.y);
  bisect_coordinate(h.w, l.w, r.w);
  drop_common_twos(l);
  drop_common_twos(r);
  return {std::move(l), std::move(r)};
}

UnitEndWeightFractions unit_end_weight_fractions(const IntegralHomogeneousCurve& h) {
  // unit_end_weight_form() with the factor 1/(n+1) and the end weights'
  // product left in the fractions: g_k = k b h_{k-1} + (n+1-k) a h_k,
  // a = w_n, b = w_0; point k = g_k's planar part / g_k's weight, weight k =
  // g_k's weight / ((n+1) a b).
  const std::size_t n = h.degree();
  const mpz_class& a = h.w.back();
  const mpz_class& b = h.w.front();
  if (sgn(a) <= 0 || sgn(b) <= 0) throw std::invalid_argument("unit_end_weight_form: non-positive end weight");
  UnitEndWeightFractions f;
  f.px.resize(n + 2);
  f.py.resize(n + 2);
  f.pw.resize(n + 2);
  for (std::size_t k = 0; k <= n + 1; ++k) {
    mpz_class cx = 0, cy = 0, cw = 0;
    if (k >= 1) {
      const mpz_class c = b * static_cast<unsigned long>(k);
      cx += c * h.x[k - 1], cy += c * h.y[k - 1], cw += c * h.w[k - 1];
    }
    if (k <= n) {
      const mpz_class c = a * static_cast<unsigned long>(n + 1 - k);
      cx += c * h.x[k], cy += c * h.y[k], cw += c * h.w[k];
    }
    f.px[k] = std::move(cx), f.py[k] = std::move(cy), f.pw[k] = std::move(cw);
  }
  f.scale = a * b * static_cast<unsigned long>(n + 1);
  return f;
}

RationalPoly<Rational> unit_end_weight_form(const IntegralHomogeneousCurve& h) {
  const UnitEndWeightFractions f = unit_end_weight_fractions(h);
  const std::size_t m = f.pw.size();
  RationalPoly<Rational> out;
  out.p.resize(m);
  out.w.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    out.p[k] = {Rational(f.px[k], f.pw[k]), Rational(f.py[k], f.pw[k])};
    out.p[k].x.canonicalize();
    out.p[k].y.canonicalize();
    out.w[k] = Rational(f.pw[k], f.scale);
    out.w[k].canonicalize();
  }
  out.w.front() = 1;  // exactly 1 already (g_0 = (n+1) a b)
  out.w.back() = 1;
  return out;
}

}  // namespace bguard
