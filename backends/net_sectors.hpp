// The premise of BG Prop. 3.9 on a constructed control net: all 0-vectors in
// a sector r_0, all 1-vectors in a sector r_1, r_0 and r_1 disjoint, both in
// the interior of a common sector of angle pi (r_1 counter-clockwise of r_0).
// Then det J > 0 everywhere: a cheap exact certificate of regularity that
// steps (4) and (5) check for every element they build (exact predicates on
// the net's own coordinates, so it certifies float nets as they are).
#pragma once

#include <vector>

#include "backends/curve_axis.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// `net` holds (n+1)(n+2)/2 points in the bguard-mesh layout (core/mesh.hpp).
/// 0-vectors run toward corner b, 1-vectors toward corner c:
///   P(i-1, j+1, k) - P(i, j, k)  and  P(i-1, j, k+1) - P(i, j, k),  i >= 1.
template <Backend B>
bool satisfies_prop39(const Vec2<typename B::FT>* net, int n) {
  using V = Vec2<typename B::FT>;
  std::vector<V> v0, v1;
  const std::size_t m = std::size_t(n) * std::size_t(n + 1) / 2;
  v0.reserve(m);
  v1.reserve(m);
  for (int i = 1; i <= n; ++i)
    for (int j = 0; j <= n - i; ++j) {
      const V& p = net[bernstein_index(n, i, j)];
      v0.push_back(net[bernstein_index(n, i - 1, j + 1)] - p);
      v1.push_back(net[bernstein_index(n, i - 1, j)] - p);
    }
  const auto c0 = vector_cone<B>(v0.begin(), v0.end());
  const auto c1 = vector_cone<B>(v1.begin(), v1.end());
  if (!c0 || !c1) return false;
  // All vectors in one open half-plane iff the four extremes are: each
  // vector lies between its cone's two extremes (an angle < pi), so it is a
  // positive combination of them (the same answer as the cone of all 2m
  // vectors, in 4 steps instead of 2m; step 5 checks every float element).
  const V ext[4] = {c0->first, c0->second, c1->first, c1->second};
  if (!vector_cone<B>(ext, ext + 4)) return false;
  return B::sign_cross(c0->second, c1->first) > 0;
}

}  // namespace bguard
