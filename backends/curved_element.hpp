// Step (4) of BG Sec. 3.4: control points of a regular Bézier triangle of
// order n over a guarding triangle (Sec. 3.3.1, Fig. 8).
//
// Frame: the guarded side is the left side of c = (p_0, ..., p_n) with guard
// o, axis d, normal n, extreme control vectors s^+ and s^-. In the paper's
// notation p_ij (i toward p_n, j toward o, k = n-i-j toward p_0):
//   p_i0 = p_i,   p_ij = x_{i,n-j} (j > 0),   x_{i,j} = K_i cap L_j,
// with K_i through q_i parallel to p_0 o, L_j through h_j = K_j cap p_n o
// parallel to d, and the q_i on a line L (direction d) that separates o from
// the control polygon and from r = dV_{n-1} cap p_n o; q_i lies in the
// interior of the cone V_i (apex p_i, bounded by -s^- and s^+), at
// t_i = (max(t_{i-1}, l_i) + min(r_i, 1)) / 2 along L.
// Points that coincide by construction (x_{0,0} = o, x_{i,i} = h_i,
// x_{i,n-1} = q_i, h_0 = o, h_{n-1} = q_{n-1}) are assigned, not recomputed,
// so that shared corners and edges are bit-identical in the float backend.
#pragma once

#include <optional>
#include <vector>

#include "backends/guard.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// Completes a curved element's net from its first row (the curve c), its
/// tip o and its second row q_0 .. q_{n-1} on a line parallel to d, with
/// q_0 on p_0 o and q_{n-1} on p_n o, ordered along d: the rows i >= 1 are
/// parallel to d and the columns parallel to p_0 o (BG Sec. 3.3.1 Fig. 8;
/// RBG Theorem 1 conditions 4 and 5 are the same rule). K_j runs through q_j
/// parallel to p_0 o, h_j = K_j cap p_n o, row m through h_m parallel to d.
/// Shared with the RBG constructions (backends/construction_rbg.hpp).
template <Backend B>
bool complete_curved_net(const Poly<typename B::FT>& c, const Vec2<typename B::FT>& o, const Vec2<typename B::FT>& d,
                         const std::vector<Vec2<typename B::FT>>& q, Vec2<typename B::FT>* net) {
  using V = Vec2<typename B::FT>;
  const int n = int(c.size()) - 1;
  const V& p0 = c.front();
  const V& pn = c.back();
  auto put = [&](int i, int j, const V& v) { net[bernstein_index(n, n - i - j, i)] = v; };
  for (int i = 0; i <= n; ++i) put(i, 0, c[i]);
  if (n == 1) {
    put(0, 1, o);
    return true;
  }
  const V e_po = o - p0, e_pn = o - pn;
  std::vector<V> h(n);
  h[0] = o;
  h[n - 1] = q[n - 1];
  for (int i = 1; i <= n - 2; ++i) {
    auto x = intersect_lines<B>(q[i], e_po, pn, e_pn);
    if (!x) return false;
    h[i] = *x;
  }
  // x_{i,m} for 0 <= i <= m <= n-1, stored as p_{i, n-m}.
  for (int m = 0; m <= n - 1; ++m)
    for (int i = 0; i <= m; ++i) {
      V x;
      if (i == m) x = h[m];
      else if (m == n - 1) x = q[i];
      else {
        auto y = intersect_lines<B>(q[i], e_po, h[m], d);
        if (!y) return false;
        x = *y;
      }
      put(i, n - m, x);
    }
  return true;
}

/// Where q_1 .. q_{n-2} go inside their feasible intervals (lower, upper)
/// along L (Sec. 3.3.1 takes the midpoints).
enum class RowPoints {
  midpoint,  ///< the paper's t_i = (lower + upper) / 2
  spread,    ///< t_i = lower + (upper - lower) / (n - i), see curved_element_net()
  short_t,   ///< exact backend (issue 10): the simplest rational in the middle half of (lower, upper)
};

/// Writes the (n+1)(n+2)/2 control points of the guarding triangle with
/// corners a = p_0, b = p_n, c = o (counter-clockwise) into `net`, in the
/// bguard-mesh layout. Returns false if a needed intersection degenerates
/// (parallel lines: only possible through rounding in the float backend).
///
/// `RowPoints::spread`: t_i = lower + (upper - lower) / (n - i) instead of the midpoint,
/// with lower = max(t_{i-1}, l_i), upper = min(r_i, 1): the same cone and
/// order conditions (strictly inside (lower, upper) for i <= n-2), but the
/// remaining interval is shared among the remaining points. The paper's
/// midpoints halve the gap to q_{n-1} at every i when upper = 1, so for
/// degree 80 q_{78} lies 2^-78 of the row from q_{79}: no double net has
/// those points distinct (smooth degree-80 and -160 curves). Only the float
/// backend's exact fallback uses it (element_fallback.hpp).
///
/// `RowPoints::short_t`: any t_i strictly inside (lower, upper) keeps the
/// cone and order conditions the midpoint has (Sec. 3.3.1 only needs q_i in
/// V_i and ordered), and the midpoint of two long parameters is long; every
/// column line through q_i, and so every interior point, inherits it. The
/// simplest rational of the middle half keeps t_i at least a quarter of the
/// gap from either end (the midpoint's spacing within a factor of 2).
template <Backend B>
bool curved_element_net(const Poly<typename B::FT>& c, const SideGuard<B>& g, Vec2<typename B::FT>* net,
                        RowPoints rows = RowPoints::midpoint) {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  const int n = int(c.size()) - 1;
  const V& p0 = c.front();
  const V& pn = c.back();
  const V& o = g.o;
  const V& d = g.axis.d;
  const V& nn = g.axis.n;
  if (n == 1) return complete_curved_net<B>(c, o, d, {}, net);  // the straight triangle itself
  // r: where the boundary ray p_{n-1} + t s^+ of cone V_{n-1} meets p_n o.
  const V e_po = o - p0, e_pn = o - pn;
  V r = pn;
  if (auto x = intersect_lines<B>(c[n - 1], g.axis.s_plus, pn, e_pn)) r = *x;
  // L: n.y = level, strictly between the highest of the polygon and r, and o.
  FT low = dot(nn, r);
  for (const V& p : c) {
    const FT h = dot(nn, p);
    if (B::compare(h, low) > 0) low = h;
  }
  const FT high = dot(nn, o);
  if (B::compare(low, high) >= 0) return false;  // o not above polygon and r: rounding only
  const FT level = B::between(low, high);
  const FT den0 = dot(nn, e_po), den1 = dot(nn, e_pn);
  if (B::compare(den0, FT(0)) == 0 || B::compare(den1, FT(0)) == 0) return false;
  std::vector<V> q(n);
  q[0] = p0 + ((level - dot(nn, p0)) / den0) * e_po;
  q[n - 1] = pn + ((level - dot(nn, pn)) / den1) * e_pn;
  const V span = q[n - 1] - q[0];
  const FT span_d = dot(d, span);
  if (B::compare(span_d, FT(0)) == 0) return false;
  auto param = [&](const V& y) { return FT(dot(d, y - q[0]) / span_d); };
  // Parameter where the ray p_i + u v meets L, if it does (n.v > 0).
  auto hit = [&](const V& p, const V& v) -> std::optional<FT> {
    const FT nv = dot(nn, v);
    if (B::compare(nv, FT(0)) <= 0) return std::nullopt;
    return param(p + ((level - dot(nn, p)) / nv) * v);
  };
  FT t_prev = 0;
  for (int i = 1; i <= n - 2; ++i) {
    FT lower = t_prev, upper = 1;
    if (auto l = hit(c[i], -g.axis.s_minus); l && B::compare(*l, lower) > 0) lower = *l;
    if (auto rr = hit(c[i], g.axis.s_plus); rr && B::compare(*rr, upper) < 0) upper = *rr;
    FT t;
    if (rows == RowPoints::spread) {
      t = lower + (upper - lower) / FT(n - i);
    } else if (rows == RowPoints::short_t) {
      const FT quarter = (upper - lower) / FT(4);
      t = B::between(lower + quarter, upper - quarter);
    } else {
      t = (lower + upper) / FT(2);
    }
    q[i] = q[0] + t * span;
    t_prev = t;
  }
  return complete_curved_net<B>(c, o, d, q, net);
}

}  // namespace bguard
