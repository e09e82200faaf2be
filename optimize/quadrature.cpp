#include "optimize/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace {
std::size_t triangle_point_count_(int m) { return std::size_t(m + 1) * std::size_t(m + 2) / 2; }
}  // namespace

namespace bguard::opt {

void gauss_legendre_01(int k, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(std::size_t(k), 0.0);
  weights.assign(std::size_t(k), 0.0);
  const double pi = std::acos(-1.0);
  for (int i = 0; i < k; ++i) {
    // Root i of P_k on [-1, 1]: Chebyshev-like start, Newton on the three-term recurrence.
    double x = std::cos(pi * (i + 0.75) / (k + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int j = 2; j <= k; ++j) {
        const double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      if (k == 1) p0 = 1, p1 = x;
      dp = k * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    {
      double p0 = 1, p1 = x;
      for (int j = 2; j <= k; ++j) {
        const double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      dp = k * (x * p1 - p0) / (x * x - 1);
    }
    nodes[std::size_t(i)] = (1 - x) / 2;  // to [0, 1]
    weights[std::size_t(i)] = 1 / ((1 - x * x) * dp * dp);  // 2 / ((1 - x^2) P'^2), halved for [0, 1]
  }
}

std::vector<QuadraturePoint> triangle_rule(int degree) {
  const int k = std::max(1, (degree + 3) / 2);  // 2k - 2 >= degree
  std::vector<double> x, w;
  gauss_legendre_01(k, x, w);
  std::vector<QuadraturePoint> rule;
  double sum = 0;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double s = x[std::size_t(i)], r = x[std::size_t(j)];
      QuadraturePoint q;
      q.lb = s;
      q.lc = (1 - s) * r;
      q.la = 1 - q.lb - q.lc;
      q.weight = w[std::size_t(i)] * w[std::size_t(j)] * (1 - s);
      sum += q.weight;
      rule.push_back(q);
    }
  for (auto& q : rule) q.weight /= sum;
  return rule;
}

std::vector<QuadraturePoint> energy_rule(int n, double lattice_weight) {
  std::vector<QuadraturePoint> rule = triangle_rule(2 * n);
  if (lattice_weight > 0) {
    const int m = std::max(n, 2);
    const double w = lattice_weight / double(triangle_point_count_(m));
    for (int i = m; i >= 0; --i)
      for (int j = m - i; j >= 0; --j) rule.push_back({double(i) / m, double(j) / m, double(m - i - j) / m, w});
  }
  return rule;
}

}  // namespace bguard::opt
