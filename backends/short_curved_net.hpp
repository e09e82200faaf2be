// Exact backend, step (4) (issue 10): a curved element's net with short
// dyadic control points, certified by the Prop. 3.9 premise.
//
// Sec. 3.3.1's net (curved_element.hpp) is one way to meet the premise of
// Prop. 3.9 (all 0-vectors in a sector r_0, all 1-vectors in a sector r_1,
// r_0 and r_1 disjoint, inside a common sector of angle pi: then det J > 0,
// the element is regular). Built exactly, its points are intersections of
// lines through the long level L and the long q_i, so every interior point
// and both straight sides carry fractions of 60-150 bits that step (5), the
// written mesh and the verifier pay for again. The premise has slack: it
// holds for every net close enough to the paper's. So here:
//   1. the paper's net is built in doubles (the float backend's construction
//      on the rounded inputs): a target, never a decision;
//   2. the first row stays the curve's exact control points and the tip the
//      exact guard o (they are not free);
//   3. each straight side p_0 o and p_n o keeps its points exactly on the
//      segment, at parameters lambda_m near the double net's, rounded to
//      dyadics inside disjoint windows, so they are strictly monotone (what
//      the adjacent straight elements of Sec. 3.3.2 need of a shared edge);
//   4. each interior point is the double net's point rounded to a dyadic
//      grid finer than the net's smallest control vector (1/16 of it);
//   5. the premise is decided exactly on the result (net_sectors.hpp).
// If 5 fails, the grid is refined (twice, by 2^-8), then the caller builds the
// paper's exact net. The element's boundary is the curve and the two
// straight sides, as in the paper, so the region it covers (and hence the
// partition of step (5)) is unchanged.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "backends/curved_element.hpp"
#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/guard.hpp"
#include "backends/net_sectors.hpp"
#include "backends/short_choices.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// Writes a certified short net for the left side of c (guard g) into `net`
/// (bguard-mesh layout), or returns false (then `net` is unspecified and the
/// caller builds the paper's exact net). Degree n >= 2.
inline bool short_curved_element_net(const Poly<InlineRational>& c, const SideGuard<ExactBackend>& g,
                                     Vec2<InlineRational>* net) {
  using Q = InlineRational;
  using V = Vec2<Q>;
  using D = Vec2<double>;
  const int n = int(c.size()) - 1;
  if (n < 2) return false;
  // 1. The paper's net in doubles (approximate conversions: a target only;
  // nearest() would round long pieces exactly through GMP).
  auto approx = [](const V& p) { return D(to_double(p.x), to_double(p.y)); };
  Poly<double> cd;
  cd.reserve(c.size());
  for (const V& p : c) cd.push_back(approx(p));
  SideGuard<FloatBackend> gd;
  gd.axis.s_minus = approx(g.axis.s_minus);
  gd.axis.s_plus = approx(g.axis.s_plus);
  gd.axis.d = approx(g.axis.d);
  gd.axis.n = approx(g.axis.n);
  gd.o = approx(g.o);  // (the net does not use x, which the exact guard may not have computed)
  const std::size_t m = triangle_point_count(n);
  std::vector<D> dn(m);
  if (!curved_element_net<FloatBackend>(cd, gd, dn.data())) return false;
  for (const D& p : dn)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  // The net's scale: its shortest 0- or 1-vector (Prop. 3.9's vectors).
  double shortest = INFINITY;
  for (int i = 1; i <= n; ++i)
    for (int j = 0; j <= n - i; ++j) {
      const D& p = dn[bernstein_index(n, i, j)];
      for (const D& q : {dn[bernstein_index(n, i - 1, j + 1)], dn[bernstein_index(n, i - 1, j)]})
        shortest = std::min(shortest, std::hypot(q.x - p.x, q.y - p.y));
    }
  if (!(shortest > 0) || !std::isfinite(shortest)) return false;
  // 3. Side parameters along a -> c (index (k, 0), k = n at p_0 .. 0 at o) and
  // b -> c (index (0, i), i = n at p_n .. 0 at o), from the double net.
  const V& o = g.o;
  auto side_params = [&](const D& from, bool side_a, std::vector<double>& lam) {
    const D dir{gd.o.x - from.x, gd.o.y - from.y};
    const double len2 = dir.x * dir.x + dir.y * dir.y;
    lam.assign(std::size_t(n) + 1, 0.0);
    lam[0] = 0, lam[std::size_t(n)] = 1;  // lambda along from -> o
    for (int t = 1; t < n; ++t) {
      const D& p = dn[side_a ? bernstein_index(n, n - t, 0) : bernstein_index(n, 0, n - t)];
      lam[std::size_t(t)] = ((p.x - from.x) * dir.x + (p.y - from.y) * dir.y) / len2;
    }
    for (int t = 0; t < n; ++t)
      if (!(lam[std::size_t(t)] < lam[std::size_t(t) + 1])) return false;
    return len2 > 0 && std::isfinite(len2);
  };
  std::vector<double> lam_a, lam_b;
  if (!side_params(cd.front(), true, lam_a) || !side_params(cd.back(), false, lam_b)) return false;
  const V ea = o - c.front(), eb = o - c.back();
  const double len_a = std::hypot(gd.o.x - cd.front().x, gd.o.y - cd.front().y),
               len_b = std::hypot(gd.o.x - cd.back().x, gd.o.y - cd.back().y);
  for (int attempt = 0; attempt < 3; ++attempt) {
    // The grid: 2^-4 of the shortest control vector, 2^-8 finer per retry
    // (the coarsest grid that keeps the premise gives the shortest numbers).
    const double radius = std::ldexp(shortest, -6 - 8 * attempt);
    const auto k = short_choice::grid_for(radius);
    if (!k) return false;
    // 2. Exact first row and tip.
    for (int i = 0; i <= n; ++i) net[bernstein_index(n, n - i, i)] = c[std::size_t(i)];
    net[bernstein_index(n, 0, 0)] = o;
    // 3. Sides: lambda rounded to a dyadic grid inside its window (a quarter
    // of the gap to each neighbour, and the point's move within radius).
    auto put_side = [&](const V& from, const V& e, const std::vector<double>& lam, double len, bool side_a) {
      for (int t = 1; t < n; ++t) {
        const double gap = std::min(lam[std::size_t(t)] - lam[std::size_t(t) - 1], lam[std::size_t(t) + 1] - lam[std::size_t(t)]);
        const double w = std::min(gap / 4, radius / len);
        const auto kw = short_choice::grid_for(w);
        if (!kw) return false;
        const double l = short_choice::round_to_grid(lam[std::size_t(t)], *kw);
        if (!std::isfinite(l)) return false;
        net[side_a ? bernstein_index(n, n - t, 0) : bernstein_index(n, 0, n - t)] = from + Q(l) * e;
      }
      return true;
    };
    if (!put_side(c.front(), ea, lam_a, len_a, true) || !put_side(c.back(), eb, lam_b, len_b, false)) return false;
    // 4. Interior points (i, j, k all >= 1 in the paper's notation).
    for (int a = 1; a < n; ++a)
      for (int b = 1; a + b < n; ++b) {
        const D& p = dn[bernstein_index(n, a, b)];
        auto q = short_choice::grid_point_inline(p.x, p.y, *k);
        if (!q) return false;
        net[bernstein_index(n, a, b)] = std::move(*q);
      }
    // 5. The certificate, exactly.
    if (satisfies_prop39<ExactBackend>(net, n)) return true;
  }
  return false;
}

}  // namespace bguard
