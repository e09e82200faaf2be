#include "clean/approximate_rational.hpp"

#include <algorithm>

#include "clean/curve_ops.hpp"

namespace bguard::clean {

Poly<Rational> hermite_cubic(const HomogeneousCurve& h) {
  const std::size_t n = h.degree();
  const Poly<Rational> p = euclidean_points(h);
  const Rational three(3), nn(static_cast<long>(n));
  // R'(0) = n (w1/w0)(p1 - p0) (RBG eq. 2 differentiated at t = 0), and a
  // cubic's P'(0) = 3 (P1 - P0): equal for l0 = n w1 / (3 w0). Likewise at 1.
  const Rational l0 = nn * h.w[1] / (three * h.w[0]);
  const Rational l1 = nn * h.w[n - 1] / (three * h.w[n]);
  Poly<Rational> c(4);
  c[0] = p[0];
  c[3] = p[n];
  c[1] = p[0] + l0 * Vec2<Rational>(p[1] - p[0]);
  c[2] = p[n] - l1 * Vec2<Rational>(p[n] - p[n - 1]);
  return c;
}

Rational squared_approximation_bound(const HomogeneousCurve& h, const Poly<Rational>& p) {
  const std::size_t n = h.degree(), m = p.size() - 1;
  Rational worst = 0;
  for (std::size_t k = 0; k <= n + m; ++k) {
    // D_k = sum_{i+j=k} C(n,i) C(m,j) / C(n+m,k) (w_i p_i - w_i P_j), with w_i p_i = xy_i (header comment).
    Vec2<Rational> d{Rational(0), Rational(0)};
    const std::size_t i0 = k > m ? k - m : 0, i1 = std::min(n, k);
    for (std::size_t i = i0; i <= i1; ++i) {
      const std::size_t j = k - i;
      const Rational c = binomial(int(n), int(i)) * binomial(int(m), int(j)) / binomial(int(n + m), int(k));
      d += c * Vec2<Rational>(h.xy[i] - h.w[i] * p[j]);
    }
    worst = std::max(worst, dot(d, d));
  }
  const Rational wmin = *std::min_element(h.w.begin(), h.w.end());
  return worst / (wmin * wmin);
}

namespace {

struct Approximator {
  Rational tol2;
  int max_depth;
  CubicChain out;

  /// h is the curve on [a, b]; false once a piece fails at the cap (then stop).
  bool run(const HomogeneousCurve& h, const Rational& a, const Rational& b, int depth) {
    Poly<Rational> c = hermite_cubic(h);
    const Rational b2 = squared_approximation_bound(h, c);
    if (b2 <= tol2) {
      out.pieces.push_back(std::move(c));
      out.breaks.push_back(b);
      out.bound_squared = std::max(out.bound_squared, b2);
      out.depth = std::max(out.depth, depth);
      return true;
    }
    if (depth >= max_depth) return false;
    // Exact homogeneous bisection: the halves' end points are R((a+b)/2)
    // exactly, shared by both, so the chain stays connected and on R.
    const auto [left, right] = bisect(h);
    const Rational mid = (a + b) / 2;
    return run(left, a, mid, depth + 1) && run(right, mid, b, depth + 1);
  }
};

std::string bound_text(double b) { return double_to_string(b); }

}  // namespace

CubicChain approximate_by_cubics(const HomogeneousCurve& h, const Rational& tol, int max_depth) {
  Approximator a{tol * tol, max_depth, {}};
  a.out.breaks.push_back(Rational(0));
  a.out.ok = a.run(h, Rational(0), Rational(1), 0);
  return std::move(a.out);
}

void approximate_rational_curves(Work& w) {
  if (w.opt.rational != RationalMode::approximate) return;
  const Rational tol = w.tolerance();
  const double tol_d = sqrt_up(tol * tol);
  const std::size_t n = w.pieces.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!w.pieces[k].alive || w.pieces[k].curve.is_polynomial()) continue;
    const HomogeneousCurve h = restricted(w.pieces[k].curve);
    if (is_point(h)) continue;  // step 1 drops it
    const CubicChain chain = approximate_by_cubics(h, tol, w.opt.approximation_max_depth);
    const std::string deg = std::to_string(h.degree());
    if (!chain.ok) {
      Change c = w.change("approximate", "rational_approximation_rejected", k,
                          "rational curve of degree " + deg + ": no chain of cubic Hermite pieces of parameter length "
                          ">= 2^-" + std::to_string(w.opt.approximation_max_depth) +
                          " has a proven distance bound within the tolerance " + bound_text(tol_d) +
                          "; rejected (not in the output)");
      c.rejected = true;
      w.note(c);
      w.replace(k, {});
      continue;
    }
    const InputCurve& in = w.pieces[k].curve;
    const std::string base = in.id;
    const CurveRole role = in.role;
    std::vector<OrientedPiece> by;
    for (std::size_t i = 0; i < chain.pieces.size(); ++i) {
      InputCurve c;
      c.id = base + "/" + std::to_string(i + 1);
      c.role = role;
      c.poles = chain.pieces[i];
      by.push_back({w.add(std::move(c), w.pieces[k].source), false});
    }
    const double bound = sqrt_up(chain.bound_squared);
    Change c = w.change("approximate", "rational_approximated", k,
                        "rational curve of degree " + deg + " replaced by " + std::to_string(chain.pieces.size()) +
                            " polynomial cubic piece(s) (Hermite: end points on the curve and end tangents parallel "
                            "to its, exactly); proven |R(t) - P(t)| <= " + bound_text(bound) + " (tolerance " +
                            bound_text(tol_d) + ") from the Bernstein coefficients of N - w P");
    c.displacement = bound;
    w.note(c);
    w.replace(k, std::move(by));
  }
}

}  // namespace bguard::clean
