#include "optimize/conformal_energy.hpp"

namespace bguard::opt {

namespace {
double power(double x, int k) {
  double r = 1;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}
double factorial(int k) {
  double r = 1;
  for (int i = 2; i <= k; ++i) r *= i;
  return r;
}
}  // namespace

BasisTable basis_table(int n, const std::vector<QuadraturePoint>& rule) {
  BasisTable T;
  T.n = n;
  T.rule = rule;
  T.per = triangle_point_count(n);
  for (const auto& q : rule) T.total_weight += q.weight;
  T.b.assign(rule.size() * T.per, 0.0);
  T.bu = T.bv = T.b;
  for (std::size_t k = 0; k < rule.size(); ++k) {
    const QuadraturePoint& p = rule[k];
    for (int i = n; i >= 0; --i)
      for (int j = n - i; j >= 0; --j) {
        const int l = n - i - j;
        const double c = factorial(n) / (factorial(i) * factorial(j) * factorial(l));
        const std::size_t q = k * T.per + bernstein_index(n, i, j);
        T.b[q] = c * power(p.la, i) * power(p.lb, j) * power(p.lc, l);
        // d/d la, d/d lb, d/d lc of la^i lb^j lc^l; u = lb, v = lc, la = 1 - u - v.
        const double da = i ? c * i * power(p.la, i - 1) * power(p.lb, j) * power(p.lc, l) : 0;
        const double db = j ? c * j * power(p.la, i) * power(p.lb, j - 1) * power(p.lc, l) : 0;
        const double dc = l ? c * l * power(p.la, i) * power(p.lb, j) * power(p.lc, l - 1) : 0;
        T.bu[q] = db - da;
        T.bv[q] = dc - da;
      }
  }
  return T;
}

}  // namespace bguard::opt
