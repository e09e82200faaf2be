// The RBG construction `rbg`: Rational Bézier Guarding, RBG 2022 Sec. 3.2-3.3.
// The App. A placements (rbg-conepair, rbg-visibility) are RbgConstruction<B, id>
// with rbg_appendix_placement.hpp choosing the tip and the second row.
//
// A piece is seen from one side as a rational curve (p_i, w_i), i = 0..n, in
// its unit-end-weight form (w_0 = w_n = 1, core/rational_bezier.hpp); the
// right side is the same construction on the reversed curve. Per side:
//  * o (Fig. 7, `--o-point`) and the auxiliary points p'_i = (1 - w_i) o + w_i p_i;
//  * guardable (Def. 5) iff the control vectors v_i and the auxiliary vectors
//    v'_i lie in one open half-plane; d and its ccw normal n come from the
//    extreme vectors of all of them (curve_axis.hpp's rule, 1-norm);
//  * blue cones V1_i (apex p_i, from v+ ccw to -v-) and red cones V2_i (apex
//    p'_i, from v'+ ccw to -v'-), v+/v- the ccw-/cw-most v_i, v'+/v'- of the v'_i.
//    A cone is the intersection of two half-planes cross(u, x - a) >= 0 with
//    u = v+ and u = v- (resp. v'+, v'-): the same two directions at every apex,
//    so the common intersection of all blue (red) cones is given by the apex
//    that maximises cross(u, .) per direction: 4 half-planes in all.
//  * Theorem 1: row 0 is the curve (points and weights), rows i >= 1 have
//    unit weights, the second row q_i lies in V1_i cap V2_i, rows are parallel
//    to d and columns parallel to p_0 -> tip (complete_curved_net()).
//  `rbg` (Sec. 3.3): the tip is the lowest point of the common region R (in n)
//  within the slab between the first and last control segments' midpoints
//  along d (tip_base(): the paper's lowest point of R can be an endpoint,
//  and then Lemma 7 fails) plus mu w^2 / w_hat n (raised above the curve's endpoints when d is not
//  parallel to the chord, see place()); the line L (parallel to d) lies strictly between the
//  higher of the two points where the straight sides enter R and the tip
//  (the paper takes the entry point itself, on the boundary; strictly above
//  keeps q_0 and q_{n-1} inside the cones, as Theorem 1's strict containment
//  needs); the q_i are evenly spaced between q_0 and q_{n-1} on L.
//  The envelope of a piece is the convex hull of its control polygon and its
//  tips: it contains the curve (convex hull property, positive weights) and
//  both elements, and shrinks to the curve under bisection (Lemma 7).
//
// Exact: every number above is rational (the 1-norm; no weight normalisation
// by roots, core/rational_bezier.hpp). The float backend computes the lowest
// point of R exactly from its doubles and rounds it (a vertex of R found in
// doubles can be rounded out of R); the rest in doubles, self-checked.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "backends/construction.hpp"
#include "backends/curved_element.hpp"
#include "backends/exact_backend.hpp"
#include "backends/net_sectors.hpp"
#include "backends/rbg_appendix_placement.hpp"

namespace bguard {

namespace rbg {

/// A closed half-plane cross(u, x - a) >= 0.
template <class FT>
struct HalfPlane {
  Vec2<FT> u, a;
};

/// The frame of one side (header comment).
template <Backend B>
struct SideFrame {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  Poly<FT> p;              ///< control points, seen from this side
  std::vector<FT> w;       ///< weights (all 1 for a polynomial piece)
  V o;                     ///< the point o of Def. 5
  Poly<FT> aux;            ///< auxiliary points p'_i
  V vm, vp, avm, avp;      ///< extreme control / auxiliary control vectors (cw-most, ccw-most)
  CurveAxis<B> axis;       ///< d, n from all of them
};

/// The point o of RBG Fig. 7 for a curve seen from its left side. "Below"
/// is away from the guarded (left) side: the chord's clockwise normal, scaled
/// so that w is the 1-norm width (as everywhere in bguard, BG Sec. 3.7).
template <Backend B>
Vec2<typename B::FT> o_point(const Poly<typename B::FT>& p, OPoint choice) {
  using FT = typename B::FT;
  const auto& p0 = p.front();
  const auto& pn = p.back();
  const Vec2<FT> mid = (p0 + pn) / FT(2);
  switch (choice) {
    case OPoint::p0: return p0;
    case OPoint::below_w: return mid - perp(pn - p0);
    case OPoint::below_half_w: return mid - perp(pn - p0) / FT(2);
    case OPoint::midpoint: break;
  }
  return mid;
}

/// The side frame of (p, w), or nullopt if the curve is not guardable (Def. 5).
template <Backend B>
std::optional<SideFrame<B>> side_frame(Poly<typename B::FT> p, std::vector<typename B::FT> w, OPoint choice) {
  using FT = typename B::FT;
  SideFrame<B> f;
  const std::size_t m = p.size();
  if (w.empty()) w.assign(m, FT(1));
  f.o = o_point<B>(p, choice);
  f.aux.reserve(m);
  for (std::size_t i = 0; i < m; ++i) f.aux.push_back(f.o + w[i] * (p[i] - f.o));
  const Poly<FT> v = control_vectors(p), av = control_vectors(f.aux);
  const auto c1 = vector_cone<B>(v.begin(), v.end());
  const auto c2 = vector_cone<B>(av.begin(), av.end());
  if (!c1 || !c2) return std::nullopt;
  Poly<FT> all = v;
  all.insert(all.end(), av.begin(), av.end());
  const auto c = vector_cone<B>(all.begin(), all.end());
  if (!c) return std::nullopt;
  f.vm = c1->first;
  f.vp = c1->second;
  f.avm = c2->first;
  f.avp = c2->second;
  f.axis = axis_from_cone<B>(c->first, c->second);
  f.p = std::move(p);
  f.w = std::move(w);
  return f;
}

/// Of the apexes pts[0 .. count), the one maximising cross(u, .): the binding
/// apex of the common intersection of the translated half-planes.
template <Backend B>
Vec2<typename B::FT> binding_apex(const Vec2<typename B::FT>& u, const Poly<typename B::FT>& pts, std::size_t count) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < count; ++i)
    if (B::sign_cross(u, pts[i] - pts[best]) > 0) best = i;
  return pts[best];
}

/// The four half-planes of R = (cap_i V1_i) cap (cap_i V2_i), i = 0 .. n-1.
template <Backend B>
std::vector<HalfPlane<typename B::FT>> common_region(const SideFrame<B>& f) {
  const std::size_t n = f.p.size() - 1;
  return {{f.vp, binding_apex<B>(f.vp, f.p, n)},
          {f.vm, binding_apex<B>(f.vm, f.p, n)},
          {f.avp, binding_apex<B>(f.avp, f.aux, n)},
          {f.avm, binding_apex<B>(f.avm, f.aux, n)}};
}

/// The lowest point in direction `up` of the intersection of half-planes
/// whose recession cones all contain `up` strictly: a vertex (two boundary
/// lines) where every half-plane holds. Exact (ExactBackend).
inline std::optional<Vec2<Rational>> lowest_point(const std::vector<HalfPlane<Rational>>& hs, const Vec2<Rational>& up) {
  std::optional<Vec2<Rational>> best;
  Rational best_h;
  for (std::size_t i = 0; i < hs.size(); ++i)
    for (std::size_t j = i + 1; j < hs.size(); ++j) {
      const auto x = intersect_lines<ExactBackend>(hs[i].a, hs[i].u, hs[j].a, hs[j].u);
      if (!x) continue;
      bool inside = true;
      for (const auto& h : hs)
        if (sgn(cross(h.u, *x - h.a)) < 0) { inside = false; break; }
      if (!inside) continue;
      const Rational hx = dot(up, *x);
      if (!best || hx < best_h) best = *x, best_h = hx;
    }
  // All boundary lines parallel (a straight piece: v+ = v-, and its
  // auxiliary points on the same line) give no vertex; the region is then the
  // half-plane of the innermost line, and every point of that line is lowest
  // (up is transversal to it). That line is the binding one: the apex that
  // no other half-plane excludes.
  if (!best)
    for (const auto& h : hs) {
      bool inside = true;
      for (const auto& g : hs)
        if (sgn(cross(g.u, h.a - g.a)) < 0) { inside = false; break; }
      if (inside) return h.a;
    }
  return best;
}

/// The lowest point in direction `up` of the intersection of half-planes on
/// the line through `b` in direction `up` (every cross(u, up) > 0, so the
/// line enters the region once and stays in it): b + s up with the smallest
/// s that satisfies every half-plane. Exact (ExactBackend).
inline std::optional<Vec2<Rational>> lowest_point_on_line(const std::vector<HalfPlane<Rational>>& hs,
                                                          const Vec2<Rational>& up, const Vec2<Rational>& b) {
  std::optional<Rational> s;
  for (const auto& h : hs) {
    const Rational rate = cross(h.u, up);
    if (sgn(rate) <= 0) return std::nullopt;  // up not strictly in the recession cone (rounded input only)
    const Rational sh = -cross(h.u, b - h.a) / rate;
    if (!s || sh > *s) s = sh;
  }
  if (!s) return std::nullopt;
  return b + *s * up;
}

/// The base point p of the tip (Sec. 3.3 step 2) for a curve with control
/// points c (seen from this side) and axis d, normal up: the lowest point of
/// R in direction `up` among the points whose level along d lies in the
/// slab [d.(p_0 + p_1)/2, d.(p_{n-1} + p_n)/2] (the midpoints of the first
/// and last control segments). It is the paper's lowest point of R whenever
/// that lies in the slab; otherwise the lowest point of R on the nearer
/// bounding line of the slab (R is convex and the height linear, so some
/// lowest point of R cap slab lies on that line). Exact (ExactBackend).
///
/// Why the slab (RBG Lemma 7): the paper's lowest point p can be the curve's
/// endpoint itself, and stay there under bisection: for every quadratic
/// piece turning towards the guarded side the cone at p_0 contains all the
/// others (R's apex is p_0), and so does a cubic whose first three control
/// points are collinear (zero curvature at p_0; the piece at that end keeps
/// it). The tip is then p_0 + mu w^2/w_hat n, at distance O(w^2) from p_0 in
/// direction ~n, so the inner angle at p_0 stays near the angle of n to the
/// chord (about 90 degrees) instead of converging to 0: "p converges to the
/// curve" does not imply Lemma 7's conclusion. The envelope then keeps a
/// fixed tangent cone at p_0 and step (2) bisects a shared corner forever
/// (tests/fixtures/fig3_*.json). Straight pieces are the extreme case: R is
/// a half-plane, every point of its line is lowest, and the apex is p_0. The
/// slab's bounds are at the fractions 1/(2n) and 1 - 1/(2n) of the chord's
/// extent along d in the limit (control vectors of a regular piece converge
/// to (p_n - p_0)/n), and p is within O(w^2) of the chord (R's boundary
/// directions converge to d at rate O(w), Lemma 7's argument), so both inner
/// angles are O(w) and Lemma 7 holds; the tip also lies strictly between p_0
/// and p_n along d, so they are strict vertices of the envelope (the shared
/// endpoint test of step (2) can certify them).
inline std::optional<Vec2<Rational>> tip_base(const std::vector<HalfPlane<Rational>>& hs, const Poly<Rational>& c,
                                              const Vec2<Rational>& d, const Vec2<Rational>& up) {
  const auto x = lowest_point(hs, up);
  if (!x) return std::nullopt;
  const std::size_t n = c.size() - 1;
  const Rational lo = dot(d, c[0] + c[1]) / 2, hi = dot(d, c[n - 1] + c[n]) / 2, level = dot(d, *x);
  Rational to;
  if (level < lo) to = lo;
  else if (level > hi) to = hi;
  else return x;
  // A point on the bounding line d.b = to, then down or up along `up` to R.
  return lowest_point_on_line(hs, up, *x + ((to - level) / dot(d, d)) * d);
}

/// The lowest point of R in B's numbers (computed exactly, then rounded).
template <Backend B>
std::optional<Vec2<typename B::FT>> lowest_point_of(const std::vector<HalfPlane<typename B::FT>>& hs,
                                                    const Vec2<typename B::FT>& up) {
  std::vector<HalfPlane<Rational>> e;
  e.reserve(hs.size());
  for (const auto& h : hs)
    e.push_back({{B::to_rational(h.u.x), B::to_rational(h.u.y)}, {B::to_rational(h.a.x), B::to_rational(h.a.y)}});
  const auto x = lowest_point(e, {B::to_rational(up.x), B::to_rational(up.y)});
  if (!x) return std::nullopt;
  return Vec2<typename B::FT>{B::from_rational(x->x), B::from_rational(x->y)};
}

/// tip_base() in B's numbers (computed exactly from B's numbers, then rounded).
template <Backend B>
std::optional<Vec2<typename B::FT>> tip_base_of(const std::vector<HalfPlane<typename B::FT>>& hs,
                                                const Poly<typename B::FT>& c, const Vec2<typename B::FT>& d,
                                                const Vec2<typename B::FT>& up) {
  auto q = [](const Vec2<typename B::FT>& v) { return Vec2<Rational>{B::to_rational(v.x), B::to_rational(v.y)}; };
  std::vector<HalfPlane<Rational>> e;
  e.reserve(hs.size());
  for (const auto& h : hs) e.push_back({q(h.u), q(h.a)});
  Poly<Rational> ce;
  ce.reserve(c.size());
  for (const auto& v : c) ce.push_back(q(v));
  const auto x = tip_base(e, ce, q(d), q(up));
  if (!x) return std::nullopt;
  return Vec2<typename B::FT>{B::from_rational(x->x), B::from_rational(x->y)};
}

/// Where the segment from `from` (outside or on the boundary of the region)
/// to `to` (strictly inside) enters the region: the largest entry parameter
/// over the half-planes, as a point.
template <Backend B>
Vec2<typename B::FT> entry_point(const std::vector<HalfPlane<typename B::FT>>& hs, const Vec2<typename B::FT>& from,
                                 const Vec2<typename B::FT>& to) {
  using FT = typename B::FT;
  FT s_max(0);
  const Vec2<FT> e = to - from;
  for (const auto& h : hs) {
    const FT h0 = cross(h.u, from - h.a);
    if (B::compare(h0, FT(0)) >= 0) continue;
    const FT rate = cross(h.u, e);  // > 0: h(to) > 0 > h(from)
    if (B::compare(rate, FT(0)) <= 0) continue;
    const FT s = FT(-h0) / rate;
    if (B::compare(s, s_max) > 0) s_max = s;
  }
  return from + s_max * e;
}

/// The RBG premise checked on a net as built (exact predicates on its own
/// numbers): the homogeneous map p* is injective by the argument of Lemma 4
/// when the top views of its control vectors relative to o (the auxiliary
/// net o + w_ij (p_ij - o)) satisfy the sector premise of BG Prop. 3.9, and h
/// is injective on it (Lemma 6) when the control net's triangles are all
/// positively oriented (the net is a simple triangulation: its boundary is
/// the curve's control polygon and two straight sides).
template <Backend B>
bool satisfies_rbg_premise(const Vec2<typename B::FT>* net, const typename B::FT* weights, int n,
                           const Vec2<typename B::FT>& o) {
  using FT = typename B::FT;
  const std::size_t m = triangle_point_count(n);
  std::vector<Vec2<FT>> aux(m);
  for (std::size_t k = 0; k < m; ++k) aux[k] = o + weights[k] * (net[k] - o);
  if (!satisfies_prop39<B>(aux.data(), n)) return false;
  for (int i = 1; i <= n; ++i)
    for (int j = 0; j <= n - i; ++j) {
      // Upward triangle (i, j, k) -> (i-1, j+1, k) -> (i-1, j, k+1): a, b, c order.
      const auto& a = net[bernstein_index(n, i, j)];
      const auto& b = net[bernstein_index(n, i - 1, j + 1)];
      const auto& c = net[bernstein_index(n, i - 1, j)];
      if (B::orientation(a, b, c) <= 0) return false;
      if (i >= 2) {  // downward triangle (i-1, j+1, k) -> (i-1, j, k+1) -> (i-2, j+1, k+1)
        const auto& d = net[bernstein_index(n, i - 2, j + 1)];
        if (B::orientation(b, d, c) <= 0) return false;
      }
    }
  return true;
}

/// Exact convex hull (counter-clockwise, no collinear vertices) with the
/// positions of two marked points in it (-1 if not a strict vertex).
template <Backend B>
Envelope<typename B::FT> hull_envelope(std::vector<Vec2<typename B::FT>> pts, const Vec2<typename B::FT>& e0,
                                       const Vec2<typename B::FT>& e1) {
  using V = Vec2<typename B::FT>;
  std::sort(pts.begin(), pts.end(), [](const V& a, const V& b) {
    const int cx = B::compare(a.x, b.x);
    return cx != 0 ? cx < 0 : B::compare(a.y, b.y) < 0;
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  std::vector<V> h(2 * pts.size() + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && B::orientation(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && B::orientation(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  int i0 = -1, i1 = -1;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h[i] == e0) i0 = int(i);
    if (h[i] == e1) i1 = int(i);
  }
  return Envelope<typename B::FT>(std::move(h), i0, i1);
}

}  // namespace rbg

/// The `rbg` construction (Sec. 3.3): the second row in the common
/// intersection of all cones; with Id = rbg_conepair / rbg_visibility, RBG
/// App. A's placements (rbg_appendix_placement.hpp) instead.
template <Backend B, ConstructionId Id = ConstructionId::rbg>
struct RbgConstruction {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  static constexpr ConstructionId id = Id;
  using Context = ConstructionContext<B>;

  /// The piece as seen from `side` (0 left, 1 right: reversed).
  static std::optional<rbg::SideFrame<B>> frame(const Piece<B>& p, int side, const Context& ctx) {
    if (side == 0) return rbg::side_frame<B>(p.c, p.w, ctx.o_point);
    return rbg::side_frame<B>(reversed(p.c), std::vector<FT>(p.w.rbegin(), p.w.rend()), ctx.o_point);
  }

  static bool guardable(const Piece<B>& p, const Context& ctx) {
    for (int side = 0; side < 2; ++side) {
      if (!(side == 0 ? p.guard_left : p.guard_right)) continue;
      if (!frame(p, side, ctx)) return false;
    }
    return true;
  }

  /// The tip and the second row of one side (Sec. 3.3), or the reason.
  struct Placement {
    V tip;
    std::vector<V> q;
    std::optional<V> rows;  ///< the rows' direction when not the axis d (App. A's chord frame)
  };

  /// rbg: Sec. 3.3. App. A: the lower of App. A's best candidate
  /// (rbg_appendix_placement.hpp) and Sec. 3.3's placement, which lies in
  /// the common intersection of all cones and so is an admissible App. A
  /// placement too (App. A seeks the minimum-height element; its candidate
  /// levels can miss Sec. 3.3's, e.g. on a symmetric arch, or be empty).
  static std::optional<Placement> place(const rbg::SideFrame<B>& f, const Piece<B>& p, const Context& ctx) {
    auto sec33 = place_sec33(f, p, ctx);
    if constexpr (Id != ConstructionId::rbg) {
      const FT w0 = B::norm(f.p.front() - f.p.back());
      const FT delta = ctx.mu * (w0 * w0 / p.w_hat);
      const bool vis = Id == ConstructionId::rbg_visibility;
      auto row = std::is_same_v<B, ExactBackend> ? rbg::place_appendix<B>(f, delta, vis)
                                                 : rbg::place_appendix_exactly<B>(f, delta, vis);
      if (row) {
        const V& n = f.axis.n;
        Placement pl{row->tip, std::move(row->q), row->d};
        // A rounding backend keeps App. A's rounded net only if it still
        // meets the premise of Theorem 1 (its q_i can lie within rounding of
        // a narrow trimmed segment's ends); Sec. 3.3's is admissible too.
        if ((!sec33 || B::compare(dot(n, pl.tip), dot(n, sec33->tip)) < 0) &&
            (std::is_same_v<B, ExactBackend> || net_meets_premise(f, pl)))
          return pl;
      }
      if (sec33 && f.p.size() > 2 && ctx.sec33_placements) ++*ctx.sec33_placements;
    }
    return sec33;
  }

  static std::optional<Placement> place_sec33(const rbg::SideFrame<B>& f, const Piece<B>& p, const Context& ctx) {
    const int n = int(f.p.size()) - 1;
    const V& p0 = f.p.front();
    const V& pn = f.p.back();
    const V& d = f.axis.d;
    const V& nn = f.axis.n;
    const auto hs = rbg::common_region<B>(f);
    // p of Sec. 3.3 step 2, kept inside the slab of tip_base() so that Lemma 7 holds.
    const auto low = rbg::tip_base_of<B>(hs, f.p, d, nn);
    if (!low) return std::nullopt;
    const FT w = B::norm(p0 - pn);
    Placement pl;
    // Sec. 3.3 step 2: tip = p + mu w^2/w_hat n. The straight sides must
    // cross a line parallel to d inside R below the tip (step 3); that needs
    // the tip above both curve endpoints in n, which holds when d is parallel
    // to the chord (the paper's figures) but not for every guarding d (the
    // 1-norm bisector of the cones). So the tip is raised, along n (which
    // keeps it in R), by the endpoints' excess over p. The raise is
    // n.(p_n - p_0)-sized, i.e. O(w^2) under bisection like the mu term, so
    // Lemma 7 (inner angles -> 0) still holds.
    FT raise = ctx.mu * (w * w / p.w_hat);
    const FT base = dot(nn, *low), nn2 = dot(nn, nn);  // moving by s n raises the level by s |n|^2
    for (const V* e : {&p0, &pn})
      if (const FT over = FT(dot(nn, *e) - base); B::compare(over, FT(0)) > 0) raise = raise + over / nn2;
    pl.tip = *low + raise * nn;
    if (n == 1) return pl;
    const V e0 = rbg::entry_point<B>(hs, p0, pl.tip), e1 = rbg::entry_point<B>(hs, pn, pl.tip);
    FT lo = dot(nn, e0);
    if (B::compare(dot(nn, e1), lo) > 0) lo = dot(nn, e1);
    const FT hi = dot(nn, pl.tip);
    if (B::compare(lo, hi) >= 0) return std::nullopt;  // rounding only
    const FT level = B::between(lo, hi);
    const V s0 = pl.tip - p0, s1 = pl.tip - pn;
    const FT den0 = dot(nn, s0), den1 = dot(nn, s1);
    if (B::compare(den0, FT(0)) <= 0 || B::compare(den1, FT(0)) <= 0) return std::nullopt;
    pl.q.resize(std::size_t(n));
    pl.q[0] = p0 + ((level - dot(nn, p0)) / den0) * s0;
    pl.q[std::size_t(n - 1)] = pn + ((level - dot(nn, pn)) / den1) * s1;
    if (B::compare(dot(d, pl.q[std::size_t(n - 1)] - pl.q[0]), FT(0)) <= 0) return std::nullopt;
    const V span = pl.q[std::size_t(n - 1)] - pl.q[0];
    for (int i = 1; i + 1 < n; ++i) pl.q[std::size_t(i)] = pl.q[0] + (FT(i) / FT(n - 1)) * span;
    return pl;
  }

  static bool make_guarded(Piece<B>& p, const Context& ctx) {
    std::vector<V> pts(p.c.begin(), p.c.end());
    p.height = FT(0);
    bool have_normal = false;
    for (int side = 0; side < 2; ++side) {
      if (!(side == 0 ? p.guard_left : p.guard_right)) continue;
      const auto f = frame(p, side, ctx);
      if (!f) return false;
      const auto pl = place(*f, p, ctx);
      if (!pl) return false;
      p.tip[std::size_t(side)] = pl->tip;
      if (!have_normal) {
        p.normal = side == 0 ? f->axis.n : V(-f->axis.n);
        have_normal = true;
      }
      // The element's height over its curve, along its normal (Sec. 4 step 2:
      // bisect the curve with the tallest element). App. A's tips are placed
      // in the chord's frame, where the axis normal can see a tip below p_0
      // (a negative height: the piece is never the one bisected, its
      // neighbour is, without end: rbg-visibility on rational D_0069); their
      // height is the tip's distance from the chord line (1-norm units).
      if constexpr (Id == ConstructionId::rbg) {
        p.height = p.height + dot(f->axis.n, pl->tip - f->p.front());
      } else {
        const V chord = f->p.back() - f->p.front();
        FT h = cross(chord, pl->tip - f->p.front()) / B::norm(chord);
        if (B::compare(h, FT(0)) < 0) h = -h;
        p.height = p.height + h;
      }
      pts.push_back(pl->tip);
    }
    if (!have_normal) {  // neither side guarded (not produced by the pipeline)
      const auto ax = curve_axis<B>(p.c);
      if (!ax) return false;
      p.normal = ax->n;
    }
    p.envelope = rbg::hull_envelope<B>(std::move(pts), p.c.front(), p.c.back());
    if (!finish_envelope(p)) return false;
    return B::is_finite(p.height);
  }

  /// The net of a placement and its weights (Theorem 1 conditions 1 and 2:
  /// row 0 carries the curve's weights, every other weight is 1); false if
  /// its lines are parallel (rounding only).
  static bool build_net(const rbg::SideFrame<B>& f, const Placement& pl, V* net, std::vector<FT>& weights) {
    const int n = int(f.p.size()) - 1;
    if (!complete_curved_net<B>(f.p, pl.tip, pl.rows ? *pl.rows : f.axis.d, pl.q, net)) return false;
    weights.assign(triangle_point_count(n), FT(1));
    for (int j = 0; j <= n; ++j) weights[bernstein_index(n, n - j, j)] = f.w[std::size_t(j)];
    return true;
  }

  static bool net_meets_premise(const rbg::SideFrame<B>& f, const Placement& pl) {
    const int n = int(f.p.size()) - 1;
    std::vector<V> net(triangle_point_count(n));
    std::vector<FT> w;
    return build_net(f, pl, net.data(), w) && rbg::satisfies_rbg_premise<B>(net.data(), w.data(), n, f.o);
  }

  static std::string element(const Piece<B>& p, int side, const Context& ctx, V* net, FT* weights, bool self_check) {
    const auto f = frame(p, side, ctx);
    if (!f) return "is not guardable (RBG Def. 5) on this side";
    const auto pl = place(*f, p, ctx);
    if (!pl) return "has a degenerate construction (the region of the second row is empty or the tip not above it: "
                    "possible only through rounding)";
    const int n = int(f->p.size()) - 1;
    std::vector<FT> local;
    if (!build_net(*f, *pl, net, local))
      return "has a degenerate construction (parallel lines: possible only through rounding)";
    if (weights) std::copy(local.begin(), local.end(), weights);
    if (self_check && !rbg::satisfies_rbg_premise<B>(net, local.data(), n, f->o))
      return "violates the premise of RBG Theorem 1 (Lemma 4 sectors or Lemma 6 net orientation; numerical degeneracy)";
    return "";
  }
};

}  // namespace bguard
