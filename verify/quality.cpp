#include "verify/quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace bguard::verify {

namespace {

using H = std::array<double, 3>;  // homogeneous (w x, w y, w)

/// Value and barycentric-direction derivatives of the homogeneous net at
/// (la, lb, lc): returns H(l) and dH/du, dH/dv with u = lb, v = lc.
void eval_net(const std::vector<H>& net, int n, double la, double lb, double lc, H& val, H& du, H& dv) {
  std::vector<H> cur = net, next;
  for (int d = n; d > 1; --d) {
    next.assign(triangle_point_count(d - 1), H{0, 0, 0});
    for (int i = d - 1; i >= 0; --i)
      for (int j = d - 1 - i; j >= 0; --j)
        for (int c = 0; c < 3; ++c)
          next[bernstein_index(d - 1, i, j)][c] = la * cur[bernstein_index(d, i + 1, j)][c] +
                                                  lb * cur[bernstein_index(d, i, j + 1)][c] +
                                                  lc * cur[bernstein_index(d, i, j)][c];
    cur.swap(next);
  }
  // cur is the degree-1 net (a, b, c): derivatives n (b - a), n (c - a).
  const H& a = cur[bernstein_index(1, 1, 0)];
  const H& b = cur[bernstein_index(1, 0, 1)];
  const H& c = cur[bernstein_index(1, 0, 0)];
  for (int k = 0; k < 3; ++k) {
    val[k] = la * a[k] + lb * b[k] + lc * c[k];
    du[k] = n * (b[k] - a[k]);
    dv[k] = n * (c[k] - a[k]);
  }
}

/// Nearest double to q (q finite and in range); a tie goes to the truncation
/// toward zero. The rounding is core's (integers only); this only settles ties.
double nearest_double(const Rational& q) {
  bool exact = false;
  const double r = bguard::nearest_double(q, &exact);  // ties to even
  if (exact) return r;
  const double d = q.get_d();  // truncated toward zero
  if (r == d || !std::isfinite(r) || !std::isfinite(d)) return std::isfinite(r) ? r : d;
  // r is the neighbour away from zero: a tie (q the midpoint, hence dyadic) goes to d.
  if (mpz_popcount(q.get_den_mpz_t()) != 1) return r;
  Rational mid = rational_from_double(d) + rational_from_double(r);
  mpq_div_2exp(mid.get_mpq_t(), mid.get_mpq_t(), 1);
  return q == mid ? d : r;
}

/// exact_double(q, out), with the quick rejection of non-dyadic q.
bool is_double(const Rational& q, double* out) {
  return mpz_popcount(q.get_den_mpz_t()) == 1 && exact_double(q, out);
}

}  // namespace

ElementQuality element_quality(const Mesh<Rational>& mesh, std::size_t t, ElementStatus exact_status,
                               const JacobianBoundOptions& opt) {
  ElementQuality q;
  const int n = mesh.degree;
  const std::size_t per = mesh.points_per_triangle();
  const bool rational = !mesh.weights.empty();
  std::vector<H> net(per);
  bool all_double = true;
  for (std::size_t i = 0; i < per; ++i) {
    const auto& p = mesh.control_points[t * per + i];
    double x, y, w = 1;
    all_double &= is_double(p.x, &x) & is_double(p.y, &y);
    x = p.x.get_d();
    y = p.y.get_d();
    if (rational) {
      all_double &= is_double(mesh.weights[t * per + i], &w);
      w = mesh.weights[t * per + i].get_d();
    }
    net[i] = {w * x, w * y, w};
  }
  const int s = std::max(2 * n, 6);
  const double r3 = std::sqrt(3.0);
  double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin, econf = 0;
  for (int i = s; i >= 0; --i)
    for (int j = s - i; j >= 0; --j) {
      const double la = double(i) / s, lb = double(j) / s, lc = double(s - i - j) / s;
      H v, du, dv;
      if (n == 1) {
        const H &a = net[0], &b = net[1], &c = net[2];
        for (int k = 0; k < 3; ++k) v[k] = la * a[k] + lb * b[k] + lc * c[k], du[k] = b[k] - a[k], dv[k] = c[k] - a[k];
      } else {
        eval_net(net, n, la, lb, lc, v, du, dv);
      }
      const double W = v[2];
      // Quotient rule: d(X/W) = (dX W - X dW) / W^2.
      const double xu = (du[0] * W - v[0] * du[2]) / (W * W), yu = (du[1] * W - v[1] * du[2]) / (W * W);
      const double xv = (dv[0] * W - v[0] * dv[2]) / (W * W), yv = (dv[1] * W - v[1] * dv[2]) / (W * W);
      // J_tau = J_phi J_psi, J_psi = [[1, -1/sqrt3], [0, 2/sqrt3]].
      const double a11 = xu, a12 = -xu / r3 + 2 * xv / r3;
      const double a21 = yu, a22 = -yu / r3 + 2 * yv / r3;
      const double det = a11 * a22 - a12 * a21;
      const double detphi = xu * yv - xv * yu;
      dmin = std::min(dmin, detphi);
      dmax = std::max(dmax, detphi);
      const double e = det > 0 ? (a11 * a11 + a12 * a12 + a21 * a21 + a22 * a22) / det
                               : std::numeric_limits<double>::infinity();
      econf = std::max(econf, e);
    }
  q.min_scaled_jacobian = dmax > 0 ? dmin / dmax : -std::numeric_limits<double>::infinity();
  q.max_conformal_distortion = econf;
  if (all_double) {
    q.rounded_status = exact_status;
  } else {
    Mesh<Rational> one;
    one.degree = n;
    one.triangles = {{0, 1, 2}};
    one.control_points.resize(per);
    for (std::size_t i = 0; i < per; ++i) {
      const auto& p = mesh.control_points[t * per + i];
      one.control_points[i] = {rational_from_double(nearest_double(p.x)), rational_from_double(nearest_double(p.y))};
      if (rational) one.weights.push_back(rational_from_double(nearest_double(mesh.weights[t * per + i])));
    }
    q.rounded_status = jacobian_bound(one, 0, opt).status;
  }
  q.regular_in_double = q.rounded_status == ElementStatus::certified_regular;
  return q;
}

}  // namespace bguard::verify
