// The float backend's sub-curve construction (BG Sec. 3.2 bisection, with the
// rounding concern of Sec. 3.7): halves whose doubles are the nearest doubles
// of the exact halves of the input curve. See float_backend.hpp.
#include <cmath>

#include "backends/float_backend.hpp"

namespace bguard {

namespace {

/// The nearest double of q; clears `all_exact` unless it is q itself.
double round_coordinate(const Rational& q, bool& all_exact) {
  bool exact = true;
  const double d = nearest_double(q, &exact);
  all_exact = all_exact && exact;
  return d;
}

/// Rounds an exact curve to doubles; keeps it in `out` unless every
/// coordinate was a double already.
Poly<double> round_curve(Poly<Rational>&& exact, FloatBackend::CurveCompanion& out) {
  Poly<double> c(exact.size());
  bool all_exact = true;
  for (std::size_t i = 0; i < exact.size(); ++i)
    c[i] = {round_coordinate(exact[i].x, all_exact), round_coordinate(exact[i].y, all_exact)};
  if (all_exact) out.exact.clear();
  else out.exact = std::move(exact);
  return c;
}

/// (a + b) / 2 if it is computed without rounding (TwoSum error zero, halving
/// exact), else false.
bool exact_half_sum(double a, double b, double& out) {
  const double s = a + b;
  if (!std::isfinite(s)) return false;
  const double bv = s - a, av = s - bv;
  if ((a - av) + (b - bv) != 0) return false;
  const double h = 0.5 * s;
  if (h + h != s) return false;  // halving a subnormal lost a bit
  out = h;
  return true;
}

}  // namespace

Poly<double> FloatBackend::curve_points(const Poly<Rational>& exact, CurveCompanion& out) {
  return round_curve(Poly<Rational>(exact), out);
}

std::pair<Poly<double>, Poly<double>> FloatBackend::bisect_curve(const Poly<double>& c, const CurveCompanion& cc,
                                                                 CurveCompanion& left, CurveCompanion& right) {
  if (cc.exact.empty()) {
    // The doubles are exact; plain de Casteljau is exact when no addition or
    // halving rounds (e.g. lattice data), which is checked step by step.
    const std::size_t m = c.size();
    Poly<double> l(m), r(m), work = c;
    bool ok = true;
    for (std::size_t k = 0; k < m && ok; ++k) {
      l[k] = work[0];
      r[m - 1 - k] = work[m - 1 - k];
      for (std::size_t i = 0; i + 1 < m - k && ok; ++i)
        ok = exact_half_sum(work[i].x, work[i + 1].x, work[i].x) && exact_half_sum(work[i].y, work[i + 1].y, work[i].y);
    }
    if (ok) {
      left.exact.clear();
      right.exact.clear();
      return {std::move(l), std::move(r)};
    }
  }
  Poly<Rational> exact;
  if (cc.exact.empty()) {
    exact.resize(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) exact[i] = {rational_from_double(c[i].x), rational_from_double(c[i].y)};
  }
  auto [el, er] = bisect(cc.exact.empty() ? exact : cc.exact);
  Poly<double> l = round_curve(std::move(el), left);
  Poly<double> r = round_curve(std::move(er), right);
  return {std::move(l), std::move(r)};
}

}  // namespace bguard
