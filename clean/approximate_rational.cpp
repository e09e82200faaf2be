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

mpz_class binom(std::size_t n, std::size_t k) {
  mpz_class r;
  mpz_bin_uiui(r.get_mpz_t(), static_cast<unsigned long>(n), static_cast<unsigned long>(k));
  return r;
}

/// hermite_cubic() and the test of squared_approximation_bound() against
/// tol^2, on the integral homogeneous form (X_i, Y_i, W_i) = F (w_i x_i,
/// w_i y_i, w_i), F > 0: the same numbers times common denominators, in
/// integers, so that no gcd is taken while bisecting (rationals would reduce
/// every product; the approximation of an arc-heavy file is dominated by it).
/// With p_i = (X_i, Y_i) / W_i:
///   P_j = A_j / d_j,  d = (W_0, 3 W_0^2, 3 W_n^2, W_n),
///   A_0 = X_0,  A_1 = 3 W_0 X_0 + n (X_1 W_0 - X_0 W_1),
///   A_2 = 3 W_n X_n - n (X_n W_{n-1} - X_{n-1} W_n),  A_3 = X_n   (likewise Y),
/// and with L = 3 W_0^2 W_n^2 (a multiple of every d_j) and
///   S_k = sum_{i+j=k} C(n,i) C(3,j) (L X_i - W_i A_j L / d_j) = L C(n+3,k) D_k,
/// the test max_k |D_k|^2 <= (tol min_i W_i)^2 is, for tol = a / b,
///   |S_k|^2 b^2 <= a^2 (L C(n+3,k) min_i W_i)^2   for every k.
/// Both sides scale alike with F, so the answer is that of the rational form.
struct IntegralTest {
  std::vector<mpz_class> ax, ay, d;  ///< the cubic's points A_j / d_j
  std::vector<mpz_class> sx, sy;     ///< S_k
  std::vector<mpz_class> scale;      ///< L C(n+3,k) min_i W_i
  bool within = false;
};

IntegralTest integral_test(const IntegralHomogeneousCurve& h, const mpz_class& a2, const mpz_class& b2) {
  const std::size_t n = h.degree(), m = 3;
  const auto& X = h.x;
  const auto& Y = h.y;
  const auto& W = h.w;
  IntegralTest t;
  const mpz_class nn = static_cast<unsigned long>(n);
  t.d = {W[0], 3 * W[0] * W[0], 3 * W[n] * W[n], W[n]};
  t.ax = {X[0], 3 * W[0] * X[0] + nn * (X[1] * W[0] - X[0] * W[1]),
          3 * W[n] * X[n] - nn * (X[n] * W[n - 1] - X[n - 1] * W[n]), X[n]};
  t.ay = {Y[0], 3 * W[0] * Y[0] + nn * (Y[1] * W[0] - Y[0] * W[1]),
          3 * W[n] * Y[n] - nn * (Y[n] * W[n - 1] - Y[n - 1] * W[n]), Y[n]};
  const mpz_class L = t.d[1] * W[n] * W[n];
  const mpz_class l_over_d[4] = {3 * W[0] * W[n] * W[n], W[n] * W[n], W[0] * W[0], 3 * W[0] * W[0] * W[n]};
  const mpz_class wmin = *std::min_element(W.begin(), W.end());
  t.within = true;
  for (std::size_t k = 0; k <= n + m; ++k) {
    mpz_class sx = 0, sy = 0;
    const std::size_t i0 = k > m ? k - m : 0, i1 = std::min(n, k);
    for (std::size_t i = i0; i <= i1; ++i) {
      const std::size_t j = k - i;
      const mpz_class c = binom(n, i) * binom(m, j);
      sx += c * (L * X[i] - W[i] * t.ax[j] * l_over_d[j]);
      sy += c * (L * Y[i] - W[i] * t.ay[j] * l_over_d[j]);
    }
    const mpz_class sc = L * binom(n + m, k) * wmin;
    if (t.within && (sx * sx + sy * sy) * b2 > a2 * sc * sc) t.within = false;
    t.sx.push_back(std::move(sx));
    t.sy.push_back(std::move(sy));
    t.scale.push_back(sc);
  }
  return t;
}

struct Approximator {
  mpz_class a2, b2;  ///< tol^2 = a2 / b2
  int max_depth;
  CubicChain out;

  /// h is the curve on [a, b]; false once a piece fails at the cap (then stop).
  bool run(const IntegralHomogeneousCurve& h, const Rational& a, const Rational& b, int depth) {
    const IntegralTest t = integral_test(h, a2, b2);
    if (t.within) {
      Poly<Rational> c(4);
      for (std::size_t j = 0; j < 4; ++j) {
        c[j] = {Rational(t.ax[j], t.d[j]), Rational(t.ay[j], t.d[j])};
        c[j].x.canonicalize();
        c[j].y.canonicalize();
      }
      Rational b2max = 0;
      for (std::size_t k = 0; k < t.sx.size(); ++k) {
        Rational r(t.sx[k] * t.sx[k] + t.sy[k] * t.sy[k], t.scale[k] * t.scale[k]);
        r.canonicalize();
        b2max = std::max(b2max, r);
      }
      out.pieces.push_back(std::move(c));
      out.breaks.push_back(b);
      out.bound_squared = std::max(out.bound_squared, b2max);
      out.depth = std::max(out.depth, depth);
      return true;
    }
    if (depth >= max_depth) return false;
    // Exact homogeneous bisection (RBG eqs. 2-3 at 1/2, division-free): the
    // halves' end points are R((a+b)/2) exactly, shared by both, so the
    // chain stays connected and on R.
    const auto [left, right] = bisect(h);
    const Rational mid = (a + b) / 2;
    return run(left, a, mid, depth + 1) && run(right, mid, b, depth + 1);
  }
};

}  // namespace

CubicChain approximate_by_cubics(const HomogeneousCurve& h, const Rational& tol, int max_depth) {
  const Rational tol2 = tol * tol;
  Approximator a{tol2.get_num(), tol2.get_den(), max_depth, {}};
  a.out.breaks.push_back(Rational(0));
  a.out.ok = a.run(integral(h), Rational(0), Rational(1), 0);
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
    const std::string deg = std::to_string(h.degree());
    if (is_straight_monotone(h)) {
      // Collinear control points, monotone along the chord: the trace is
      // exactly the segment (curve_ops.hpp), so the line is the same point
      // set (Hausdorff distance 0), only parametrised differently.
      const InputCurve& in = w.pieces[k].curve;
      const std::size_t line = w.add(make_line(first_point(h), last_point(h), in.id + "/1", in.role), w.pieces[k].source);
      Change c = w.change("approximate", "rational_approximated", k,
                          "rational curve of degree " + deg + " with collinear control points, monotone along its "
                          "chord: the trace is exactly the segment between its ends, written as 1 line (same trace)");
      c.displacement = 0.0;
      w.note(c);
      w.replace(k, {{line, false}});
      continue;
    }
    const CubicChain chain = approximate_by_cubics(h, tol, w.opt.approximation_max_depth);
    if (!chain.ok) {
      Change c = w.change("approximate", "rational_approximation_rejected", k,
                          "rational curve of degree " + deg + ": no chain of cubic Hermite pieces of parameter length "
                          ">= 2^-" + std::to_string(w.opt.approximation_max_depth) +
                          " has a proven distance bound within the tolerance " + double_to_string(tol_d) +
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
                            "to its, exactly); proven |R(t) - P(t)| <= " + double_to_string(bound) + " (tolerance " +
                            double_to_string(tol_d) + ") from the Bernstein coefficients of N - w P");
    c.displacement = bound;
    w.note(c);
    w.replace(k, std::move(by));
  }
}

}  // namespace bguard::clean
