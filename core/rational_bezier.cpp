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

}  // namespace bguard
