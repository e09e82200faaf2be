#include "io/node_layout.hpp"

namespace bguard::io {

std::vector<LatticeNode> triangle_node_layout(int n) {
  std::vector<LatticeNode> nodes;
  nodes.reserve(triangle_point_count(n));
  // Ring by ring: a ring of order o has its corner a at lattice point
  // (lo, lo) and spans o steps; the next ring inward starts one step further
  // in along both axes and is 3 steps shorter.
  int lo = 0, o = n;
  for (; o > 0; lo += 1, o -= 3) {
    nodes.push_back({lo, lo});
    nodes.push_back({lo + o, lo});
    nodes.push_back({lo, lo + o});
    for (int k = 1; k < o; ++k) nodes.push_back({lo + k, lo});          // edge a->b
    for (int k = 1; k < o; ++k) nodes.push_back({lo + o - k, lo + k});  // edge b->c
    for (int k = 1; k < o; ++k) nodes.push_back({lo, lo + o - k});      // edge c->a
  }
  if (o == 0) nodes.push_back({lo, lo});  // a centre node (n = 0 mod 3)
  return nodes;
}

std::vector<std::size_t> edge_control_slots(int n, int e) {
  std::vector<std::size_t> s(std::size_t(n) + 1);
  for (int k = 0; k <= n; ++k) {
    if (e == 0) s[std::size_t(k)] = bernstein_index(n, n - k, k);      // (n-k, k, 0)
    else if (e == 1) s[std::size_t(k)] = bernstein_index(n, 0, n - k); // (0, n-k, k)
    else s[std::size_t(k)] = bernstein_index(n, k, 0);                 // (k, 0, n-k)
  }
  return s;
}

int gmsh_triangle_type(int n) {
  // MSH_TRI_3, _6, _10, _15, _21, _28, _36, _45, _55, _66 (gmsh's GmshDefines.h).
  static constexpr int types[] = {0, 2, 9, 21, 23, 25, 42, 43, 44, 45, 46};
  return n >= 1 && n <= kMaxGmshOrder ? types[n] : 0;
}

int gmsh_line_type(int n) {
  // MSH_LIN_2, _3, _4, _5, _6, _7, _8, _9, _10, _11.
  static constexpr int types[] = {0, 1, 8, 26, 27, 28, 62, 63, 64, 65, 66};
  return n >= 1 && n <= kMaxGmshOrder ? types[n] : 0;
}

}  // namespace bguard::io
