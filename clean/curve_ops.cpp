#include "clean/curve_ops.hpp"

#include <algorithm>
#include <cmath>

#include "core/bezier.hpp"

namespace bguard::clean {

HomogeneousCurve restricted(const InputCurve& c) {
  const HomogeneousCurve h = homogeneous(c);
  if (c.t_start == 0 && c.t_end == 1) return h;
  return restrict_to(h, c.t_start, c.t_end);
}

InputCurve make_curve(const HomogeneousCurve& h, std::string id, CurveRole role) {
  InputCurve c;
  c.id = std::move(id);
  c.role = role;
  c.poles = euclidean_points(h);
  const bool poly = std::all_of(h.w.begin(), h.w.end(), [&](const Rational& w) { return w == h.w.front(); });
  if (!poly) {
    for (const auto& w : h.w) c.weights.push_back(Rational(w / h.w.front()));
  }
  return c;
}

InputCurve make_line(const Vec2<Rational>& a, const Vec2<Rational>& b, std::string id, CurveRole role) {
  InputCurve c;
  c.id = std::move(id);
  c.role = role;
  c.poles = {a, b};
  return c;
}

Vec2<Rational> point_at(const HomogeneousCurve& h, const Rational& t) {
  const Vec2<Rational> xy = evaluate(h.xy, t);
  Poly<Rational> w;
  for (const auto& v : h.w) w.push_back({v, Rational(0)});
  const Rational W = evaluate(w, t).x;
  return {Rational(xy.x / W), Rational(xy.y / W)};
}

Vec2<Rational> first_point(const HomogeneousCurve& h) { return h.xy.front() / h.w.front(); }
Vec2<Rational> last_point(const HomogeneousCurve& h) { return h.xy.back() / h.w.back(); }

bool is_point(const HomogeneousCurve& h) {
  const Poly<Rational> p = euclidean_points(h);
  return std::all_of(p.begin(), p.end(), [&](const auto& q) { return q == p.front(); });
}

bool is_straight_monotone(const HomogeneousCurve& h) {
  const Poly<Rational> p = euclidean_points(h);
  const Vec2<Rational> d = p.back() - p.front();
  if (sgn(d.x) == 0 && sgn(d.y) == 0) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (sgn(cross(d, Vec2<Rational>(p[i] - p.front()))) != 0) return false;
    if (i + 1 < p.size() && sgn(dot(d, Vec2<Rational>(p[i + 1] - p[i]))) < 0) return false;
  }
  return true;
}

HomogeneousCurve with_end_point(HomogeneousCurve h, int end, const Vec2<Rational>& p) {
  const std::size_t k = end == 0 ? 0 : h.xy.size() - 1;
  h.xy[k] = h.w[k] * p;
  return h;
}

Rational squared_distance_to_segment(const Vec2<Rational>& q, const Vec2<Rational>& a, const Vec2<Rational>& b) {
  const Vec2<Rational> d = b - a, v = q - a;
  const Rational dd = dot(d, d);
  if (sgn(dd) == 0) return dot(v, v);
  const Rational t = dot(v, d);
  if (sgn(t) <= 0) return dot(v, v);
  if (t >= dd) {
    const Vec2<Rational> u = q - b;
    return dot(u, u);
  }
  const Rational c = cross(d, v);
  return c * c / dd;
}

Rational squared_chord_deviation(const HomogeneousCurve& h) {
  const Poly<Rational> p = euclidean_points(h);
  Rational m = 0;
  for (const auto& q : p) m = std::max(m, squared_distance_to_segment(q, p.front(), p.back()));
  return m;
}

double sqrt_up(const Rational& squared) {
  if (sgn(squared) <= 0) return 0;
  double r = std::sqrt(nearest_double(squared));
  // nearest_double is within half an ulp, sqrt within half an ulp more: two
  // steps up, then confirm r^2 >= squared exactly.
  r = std::nextafter(std::nextafter(r, HUGE_VAL), HUGE_VAL);
  while (Rational(rational_from_double(r) * rational_from_double(r)) < squared) r = std::nextafter(r, HUGE_VAL);
  return r;
}

DoubleCurve to_double_curve(const HomogeneousCurve& h) {
  DoubleCurve c;
  for (std::size_t i = 0; i < h.xy.size(); ++i) {
    c.x.push_back(nearest_double(h.xy[i].x));
    c.y.push_back(nearest_double(h.xy[i].y));
    c.w.push_back(nearest_double(h.w[i]));
  }
  return c;
}

void eval_double(const DoubleCurve& c, double t, double* px, double* py, double* dx, double* dy) {
  std::vector<double> x = c.x, y = c.y, w = c.w;
  const std::size_t n = x.size() - 1;
  const double u = 1 - t;
  double x1 = 0, y1 = 0, w1 = 0, x0 = 0, y0 = 0, w0 = 0;
  for (std::size_t r = n; r > 0; --r) {
    if (r == 1) {
      x0 = x[0], y0 = y[0], w0 = w[0], x1 = x[1], y1 = y[1], w1 = w[1];
    }
    for (std::size_t i = 0; i < r; ++i) {
      x[i] = u * x[i] + t * x[i + 1];
      y[i] = u * y[i] + t * y[i + 1];
      w[i] = u * w[i] + t * w[i + 1];
    }
  }
  if (n == 0) {
    *px = x[0] / w[0];
    *py = y[0] / w[0];
    if (dx) *dx = *dy = 0;
    return;
  }
  const double W = w[0];
  *px = x[0] / W;
  *py = y[0] / W;
  if (dx) {
    // Homogeneous derivative n (P1 - P0) of the last de Casteljau level, then the quotient rule.
    const double hx = double(n) * (x1 - x0), hy = double(n) * (y1 - y0), hw = double(n) * (w1 - w0);
    *dx = (hx * W - x[0] * hw) / (W * W);
    *dy = (hy * W - y[0] * hw) / (W * W);
  }
}

Rational short_parameter(const Rational& lo, const Rational& hi) {
  if (lo == hi) return lo;
  return simplest_between(lo, hi);
}

Rational box_size(const HomogeneousCurve& h) {
  const Poly<Rational> p = euclidean_points(h);
  Rational x0 = p[0].x, x1 = x0, y0 = p[0].y, y1 = y0;
  for (const auto& q : p) {
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  return std::max(Rational(x1 - x0), Rational(y1 - y0));
}

}  // namespace bguard::clean
