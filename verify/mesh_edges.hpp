// Edge access and edge-adjacency of a bguard mesh (docs/formats.md: edge 0 is
// a->b, 1 is b->c, 2 is c->a), shared by the continuity and partition checks.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "core/mesh.hpp"

namespace bguard::verify {

/// Layout positions of the n+1 control points of edge e of a degree-n triangle,
/// in edge direction.
inline std::vector<std::size_t> edge_positions(int n, int e) {
  std::vector<std::size_t> pos(n + 1);
  for (int s = 0; s <= n; ++s) {
    if (e == 0) pos[s] = bernstein_index(n, n - s, s);      // (n-s, s, 0)
    else if (e == 1) pos[s] = bernstein_index(n, 0, n - s);  // (0, n-s, s)
    else pos[s] = bernstein_index(n, s, 0);                  // (s, 0, n-s)
  }
  return pos;
}

/// Start and end vertex ids of edge e of triangle tri.
inline std::pair<std::int64_t, std::int64_t> edge_vertices(const std::array<std::int64_t, 3>& tri, int e) {
  return {tri[e], tri[(e + 1) % 3]};
}

/// One use of an undirected edge by a triangle side.
struct EdgeUse {
  std::int64_t triangle;
  int edge;
  bool forward;  ///< true when the side runs from the smaller to the larger vertex id
};

/// Undirected edge (min id, max id) -> its uses.
using EdgeMap = std::map<std::pair<std::int64_t, std::int64_t>, std::vector<EdgeUse>>;

inline EdgeMap build_edge_map(const Mesh<Rational>& m) {
  EdgeMap em;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      auto [u, v] = edge_vertices(m.triangles[t], e);
      if (u == v) continue;  // degenerate, reported by the partition check
      em[{std::min(u, v), std::max(u, v)}].push_back(EdgeUse{std::int64_t(t), e, u < v});
    }
  return em;
}

}  // namespace bguard::verify
