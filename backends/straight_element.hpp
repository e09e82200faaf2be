// Step (5) of BG Sec. 3.4: control points of a straight-edge triangle
// (Sec. 3.3.2, Fig. 9). At most edge (a, b) carries prescribed, strictly
// monotone control points e_0 = a, ..., e_n = b (adopted from the adjacent
// guarding triangle); with k = n-i-j (paper: i toward b, j toward c):
//   p_i0 = e_i,   p_ij = (k a + i b + j c) / n  (j > 0).
// Edge control points of every mesh edge are built once and copied into the
// elements that share it, so C0 continuity is bit-exact in every backend.
#pragma once

#include "backends/backend_concept.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// The linear (uniform) point (k a + i b + j c) / n, with k = n - i - j.
/// Evaluated as ((k a + i b) + j c) / n per coordinate, so that on an edge (one
/// coefficient 0) both elements sharing it compute the same double.
template <Backend B>
Vec2<typename B::FT> linear_point(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b,
                                  const Vec2<typename B::FT>& c, int n, int i, int j) {
  using FT = typename B::FT;
  const FT k(n - i - j), fi(i), fj(j), fn(n);
  return {FT((FT(k * a.x + fi * b.x) + fj * c.x) / fn), FT((FT(k * a.y + fi * b.y) + fj * c.y) / fn)};
}

/// Fills the interior (j > 0, away from edge ab) of a straight element whose
/// edge points are already in `net` (layout of core/mesh.hpp, corners a, b, c).
/// Only points with all three Bernstein indices > 0 are written.
template <Backend B>
void straight_element_interior(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b,
                               const Vec2<typename B::FT>& c, int n, Vec2<typename B::FT>* net) {
  for (int i = 1; i < n; ++i)            // paper i toward b
    for (int j = 1; i + j < n; ++j)      // paper j toward c, k = n-i-j > 0
      net[bernstein_index(n, n - i - j, i)] = linear_point<B>(a, b, c, n, i, j);
}

}  // namespace bguard
