#include "optimize/curve_pieces.hpp"

namespace bguard::opt {

bool degree_fits(const InputCurve& c, int n) {
  return c.is_polynomial() ? int(c.degree()) <= n : int(c.degree()) + 1 <= n;
}

ExactPiece canonical_piece(const InputCurve& c, const Rational& t0, const Rational& t1, int n, bool rational_mesh) {
  ExactPiece e;
  if (c.is_polynomial()) {
    // The verifier's polynomial rule: restricted poles, elevated; unit weights.
    e.p = elevate_to(restrict_to(Poly<Rational>(c.poles), t0, t1), std::size_t(n));
    if (rational_mesh) e.w.assign(std::size_t(n + 1), Rational(1));
    return e;
  }
  const HomogeneousCurve C = restrict_to(homogeneous(c), t0, t1);
  // The unit-end-weight form of the restriction elevated to n - 1 (= that of
  // the restriction, elevated to n: the factor depends only on the end weights).
  const RationalPoly<Rational> U = unit_end_weight_form(elevate_to(C, std::size_t(n - 1)));
  e.p = U.p;
  e.w = U.w;
  return e;
}

Vec2<Rational> curve_point(const InputCurve& c, const Rational& t) {
  if (c.is_polynomial()) return evaluate(Poly<Rational>(c.poles), t);
  const HomogeneousCurve h = homogeneous(c);
  Poly<Rational> xy = h.xy;
  std::vector<Vec2<Rational>> w;
  for (const Rational& v : h.w) w.push_back({v, Rational(0)});
  const Vec2<Rational> num = evaluate(xy, t);
  const Vec2<Rational> den = evaluate(Poly<Rational>(w), t);
  return {num.x / den.x, num.y / den.x};
}

CurveDoubles curve_doubles(const InputCurve& c) {
  CurveDoubles d;
  d.rational = !c.is_polynomial();
  const HomogeneousCurve h = homogeneous(c);
  for (std::size_t i = 0; i < h.w.size(); ++i) {
    if (d.rational) {
      d.hx.push_back(h.xy[i].x.get_d());
      d.hy.push_back(h.xy[i].y.get_d());
      d.hw.push_back(h.w[i].get_d());
    } else {
      d.hx.push_back(c.poles[i].x.get_d());
      d.hy.push_back(c.poles[i].y.get_d());
      d.hw.push_back(1.0);
    }
  }
  return d;
}

}  // namespace bguard::opt
