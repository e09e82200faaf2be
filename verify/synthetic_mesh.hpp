// Synthetic regular meshes for the verifier's benchmark and tests: a grid of
// rows x cols squares over [0, cols] x [0, rows], each split into two
// triangles, degree n, control points at the affine positions moved by the
// smooth bump d(x, y) = eps * x (cols - x) y (rows - y) / (cols rows)^2 * (1, 1/2),
// which vanishes on the rectangle (so the boundary stays on it) and is the
// same function for every triangle (so shared edges stay identical).
// With `round_to_double` every coordinate is rounded to a double afterwards
// (still continuous: equal inputs round equally).
#pragma once

#include "core/mesh.hpp"

namespace bguard::verify {

inline Mesh<Rational> synthetic_grid_mesh(int rows, int cols, int n, const Rational& eps, bool round_to_double) {
  Mesh<Rational> m;
  m.degree = n;
  m.domain = DomainMode::bbox;
  m.rectangle = {Vec2<Rational>(Rational(0), Rational(0)), Vec2<Rational>(Rational(cols), Rational(rows))};
  auto warp = [&](const Vec2<Rational>& p) {
    const Rational s = eps * p.x * (Rational(cols) - p.x) * p.y * (Rational(rows) - p.y) /
                       (Rational(cols) * Rational(rows) * Rational(cols) * Rational(rows));
    Vec2<Rational> q(p.x + s, p.y + s / 2);
    if (round_to_double) q = {rational_from_double(q.x.get_d()), rational_from_double(q.y.get_d())};
    return q;
  };
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c) m.vertices.push_back(warp(Vec2<Rational>(Rational(c), Rational(r))));
  auto vid = [&](int r, int c) { return std::int64_t(r) * (cols + 1) + c; };
  auto add = [&](std::int64_t a, std::int64_t b, std::int64_t cc, Vec2<Rational> A, Vec2<Rational> B,
                 Vec2<Rational> C) {
    m.triangles.push_back({a, b, cc});
    for (int i = n; i >= 0; --i)
      for (int j = n - i; j >= 0; --j) {
        const int k = n - i - j;
        const Vec2<Rational> p((Rational(i) * A.x + Rational(j) * B.x + Rational(k) * C.x) / n,
                               (Rational(i) * A.y + Rational(j) * B.y + Rational(k) * C.y) / n);
        m.control_points.push_back(warp(p));
      }
    m.curved.push_back(0);
  };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const Vec2<Rational> p00{Rational(c), Rational(r)}, p10{Rational(c + 1), Rational(r)},
          p01{Rational(c), Rational(r + 1)}, p11{Rational(c + 1), Rational(r + 1)};
      add(vid(r, c), vid(r, c + 1), vid(r + 1, c + 1), p00, p10, p11);
      add(vid(r, c), vid(r + 1, c + 1), vid(r + 1, c), p00, p11, p01);
    }
  return m;
}

}  // namespace bguard::verify
