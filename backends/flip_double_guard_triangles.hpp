// Step (3) of BG Sec. 3.4: a straight triangle may touch at most one
// guarding triangle. The paper splits every triangle edge-adjacent to two
// (or three) guarding triangles at an interior point, which adds two
// triangles each. The step asks only for *a* triangulation of the straight
// region that keeps the guarding triangles' edges, so a triangle touching
// two of them whose third edge is shared with a straight triangle touching
// none is fixed by flipping that edge instead: both new triangles touch one
// guarding triangle each, and the mesh has two elements fewer than with the
// split. The flip is made only where its two triangles are no worse shaped
// (smallest corner angle) than the split's; what is left (no such
// neighbour, a non-convex quadrilateral, a worse shape, three guard edges)
// is split as the paper does.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <unordered_map>
#include <set>
#include <utility>
#include <vector>

#include "backends/backend_concept.hpp"
#include "core/vec2.hpp"

namespace bguard {

/// Flips, in `faces` (counter-clockwise corner ids into `points`, the
/// straight region's triangulation), the third edge of every triangle with
/// exactly two edges in `guard_edges` (keys (min, max)) whose neighbour
/// across it has no guard edge and forms a strictly convex quadrilateral
/// with it (decided by the backend's exact orientation predicate). Returns
/// the number of flips. Triangles are processed in index order, so the
/// result is deterministic; the faces keep their indices.
namespace detail {
struct D2 {
  double x, y;
};
/// The smallest sine of the corner angles of triangle (a, b, c): 0 for a
/// degenerate one, sqrt(3)/2 for an equilateral one.
inline double min_sine(const D2& a, const D2& b, const D2& c) {
  const double cross = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  const double la = std::hypot(c.x - b.x, c.y - b.y), lb = std::hypot(a.x - c.x, a.y - c.y),
               lc = std::hypot(b.x - a.x, b.y - a.y);
  // sin at a = cross / (lb lc); the smallest angle is opposite the shortest side.
  const double m = std::max({lb * lc, lc * la, la * lb});
  return m > 0 ? cross / m : 0;
}
}  // namespace detail

template <Backend B>
std::size_t flip_double_guard_triangles(std::vector<std::array<std::size_t, 3>>& faces,
                                        const std::vector<Vec2<typename B::FT>>& points,
                                        const std::set<std::pair<std::size_t, std::size_t>>& guard_edges) {
  using Key = std::pair<std::size_t, std::size_t>;
  using detail::D2;
  using detail::min_sine;
  auto d2 = [](const Vec2<typename B::FT>& p) { return D2{to_double(p.x), to_double(p.y)}; };
  auto key = [](std::size_t a, std::size_t b) { return Key{std::min(a, b), std::max(a, b)}; };
  auto is_guard = [&](std::size_t a, std::size_t b) { return guard_edges.count(key(a, b)) != 0; };
  // The face on the left of each directed edge a -> b (hashed: only looked
  // up, never iterated; the ordered map was 2 % of exact D 1,000 in callgrind).
  struct KeyHash {
    std::size_t operator()(const Key& k) const { return k.first * 0x9E3779B97F4A7C15ull ^ k.second; }
  };
  std::unordered_map<Key, std::size_t, KeyHash> left_of;
  left_of.reserve(3 * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int e = 0; e < 3; ++e) left_of[{faces[f][e], faces[f][(e + 1) % 3]}] = f;
  std::size_t flips = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    int guards = 0, free_edge = -1;
    for (int e = 0; e < 3; ++e) {
      if (is_guard(t[e], t[(e + 1) % 3])) ++guards;
      else free_edge = e;
    }
    if (guards != 2) continue;
    // t = (u, w, v) counter-clockwise with u -> w its non-guard edge.
    const std::size_t u = t[free_edge], w = t[(free_edge + 1) % 3], v = t[(free_edge + 2) % 3];
    const auto it = left_of.find({w, u});
    if (it == left_of.end()) continue;  // u -> w bounds the region (the rectangle or the domain)
    const std::size_t g = it->second;
    const auto& s = faces[g];
    std::size_t z = s[0];
    for (int k = 0; k < 3; ++k)
      if (s[k] != u && s[k] != w) z = s[k];
    if (is_guard(u, z) || is_guard(z, w)) continue;  // the neighbour touches a guarding triangle itself
    // The quadrilateral u, z, w, v (counter-clockwise) is strictly convex
    // iff both new triangles are positively oriented.
    if (B::orientation(points[u], points[z], points[v]) <= 0 || B::orientation(points[z], points[w], points[v]) <= 0)
      continue;
    // Only where the flip is no worse in shape than the paper's split: the
    // smallest corner sine of the two new triangles at least that of the
    // three centroid triangles and of the neighbour it replaces (doubles:
    // this only chooses between two valid triangulations).
    const D2 pu = d2(points[u]), pw = d2(points[w]), pv = d2(points[v]), pz = d2(points[z]);
    const D2 c{(pu.x + pw.x + pv.x) / 3, (pu.y + pw.y + pv.y) / 3};
    const double split = std::min({min_sine(pu, pw, c), min_sine(pw, pv, c), min_sine(pv, pu, c), min_sine(pw, pu, pz)});
    if (!(std::min(min_sine(pu, pz, pv), min_sine(pz, pw, pv)) >= split)) continue;
    faces[f] = {u, z, v};
    faces[g] = {z, w, v};
    left_of.erase({u, w});
    left_of.erase({w, u});
    left_of[{u, z}] = f;
    left_of[{z, v}] = f;
    left_of[{v, u}] = f;
    left_of[{z, w}] = g;
    left_of[{w, v}] = g;
    left_of[{v, z}] = g;
    ++flips;
  }
  return flips;
}

}  // namespace bguard
