// Step (5) of BG Sec. 3.4: control points of a straight-edge triangle
// (Sec. 3.3.2, Fig. 9). At most edge (a, b) carries prescribed, strictly
// monotone control points e_0 = a, ..., e_n = b (adopted from the adjacent
// guarding triangle); with k = n-i-j (paper: i toward b, j toward c):
//   p_i0 = e_i,   p_ij = (k a + i b + j c) / n  (j > 0).
// Edge control points of every mesh edge are built once and copied into the
// elements that share it, so C0 continuity is bit-exact in every backend; the
// corners are the vertices themselves.
#pragma once

#include <type_traits>
#include <vector>

#include "backends/backend_concept.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// The linear (uniform) point (k a + i b + j c) / n with k = n - i - j,
/// evaluated as a + (i (b - a) + j (c - a)) / n: a coordinate shared by a, b
/// and c (an axis-parallel rectangle side) is reproduced exactly in doubles.
template <Backend B>
Vec2<typename B::FT> linear_point(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b,
                                  const Vec2<typename B::FT>& c, int n, int i, int j) {
  using FT = typename B::FT;
  const FT fi(i), fj(j), fn(n);
  return {FT(a.x + FT(fi * FT(b.x - a.x) + fj * FT(c.x - a.x)) / fn),
          FT(a.y + FT(fi * FT(b.y - a.y) + fj * FT(c.y - a.y)) / fn)};
}

/// Uniform control points of the straight edge a -> b (n+1 points); the end
/// points are a and b themselves, not recomputed.
template <Backend B>
std::vector<Vec2<typename B::FT>> linear_edge(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b, int n) {
  std::vector<Vec2<typename B::FT>> pts;
  pts.reserve(std::size_t(n) + 1);
  pts.push_back(a);
  if constexpr (std::is_same_v<typename B::FT, double>) {
    for (int t = 1; t < n; ++t) pts.push_back(linear_point<B>(a, b, a, n, t, 0));
  } else {
    const Vec2<typename B::FT> step = (b - a) / typename B::FT(n);
    for (int t = 1; t < n; ++t) pts.push_back(pts.back() + step);
  }
  pts.push_back(b);
  return pts;
}

/// Fills the interior (j > 0, away from edge ab) of a straight element whose
/// edge points are already in `net` (layout of core/mesh.hpp, corners a, b, c).
/// Only points with all three Bernstein indices > 0 are written.
template <Backend B>
void straight_element_interior(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b,
                               const Vec2<typename B::FT>& c, int n, Vec2<typename B::FT>* net) {
  using FT = typename B::FT;
  if (n < 3) return;  // no interior points
  if constexpr (std::is_same_v<FT, double>) {
    for (int i = 1; i < n; ++i)        // paper i toward b
      for (int j = 1; i + j < n; ++j)  // paper j toward c, k = n-i-j > 0
        net[bernstein_index(n, n - i - j, i)] = linear_point<B>(a, b, c, n, i, j);
  } else {
    // Exact: the same points, from the two steps (b-a)/n and (c-a)/n.
    const Vec2<FT> u = (b - a) / FT(n), v = (c - a) / FT(n);
    for (int i = 1; i < n; ++i) {
      Vec2<FT> row = a + FT(i) * u;
      for (int j = 1; i + j < n; ++j) {
        row += v;
        net[bernstein_index(n, n - i - j, i)] = row;
      }
    }
  }
}

}  // namespace bguard
