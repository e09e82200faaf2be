// Helpers for the verifier tests: single elements and an independent exact
// det J evaluation (from the control net's derivatives, not the coefficients).
#pragma once

#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "verify/jacobian_bound.hpp"

namespace bguard::verify::test {

inline Mesh<Rational> element(int n, std::vector<Vec2<Rational>> pts, std::vector<Rational> w = {}) {
  Mesh<Rational> m;
  m.degree = n;
  m.triangles = {{0, 1, 2}};
  m.control_points = std::move(pts);
  m.weights = std::move(w);
  m.vertices = {m.control_points[bernstein_index(n, n, 0)], m.control_points[bernstein_index(n, 0, n)],
                m.control_points[bernstein_index(n, 0, 0)]};
  return m;
}

inline Vec2<Rational> P(const char* x, const char* y) { return {Rational(x), Rational(y)}; }

/// Exact det J of a polynomial element at barycentric (la, lb, lc), computed by
/// de Casteljau on the u- and v-difference nets (independent of det_coefficients).
inline Rational det_at(const Mesh<Rational>& m, const Rational& la, const Rational& lb, const Rational& lc) {
  const int n = m.degree;
  std::vector<Vec2<Rational>> du, dv;
  for (int i = n - 1; i >= 0; --i)
    for (int j = n - 1 - i; j >= 0; --j) {
      const auto& pa = m.control_point(0, i + 1, j);
      du.push_back(m.control_point(0, i, j + 1) - pa);
      dv.push_back(m.control_point(0, i, j) - pa);
    }
  auto eval = [&](std::vector<Vec2<Rational>> net) {
    for (int d = n - 1; d > 0; --d) {
      std::vector<Vec2<Rational>> nx(triangle_point_count(d - 1));
      for (int i = d - 1; i >= 0; --i)
        for (int j = d - 1 - i; j >= 0; --j)
          nx[bernstein_index(d - 1, i, j)] = la * net[bernstein_index(d, i + 1, j)] +
                                             lb * net[bernstein_index(d, i, j + 1)] + lc * net[bernstein_index(d, i, j)];
      net.swap(nx);
    }
    return net[0];
  };
  const Vec2<Rational> a = eval(du), b = eval(dv);
  return Rational(n * n) * cross(a, b);
}

}  // namespace bguard::verify::test
