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
#include "backends/exact_combination.hpp"
#include "backends/exact_intervals.hpp"
#include "backends/float_fallback.hpp"
#include "backends/net_sectors.hpp"
#include "backends/rbg_appendix_placement.hpp"
#include "backends/rbg_interval_numbers.hpp"
#include "backends/short_choices.hpp"

namespace bguard {

namespace rbg {

/// The exact backend's numbers (core/inline_rational.hpp).
using ExactQ = ExactBackend::FT;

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

/// vector_cone() over v1 followed by v2 (may be null) for exact numbers: the
/// same steps and the same result, each sign decided on enclosures of the
/// vectors (converted once per vector, instead of once per predicate as the
/// exact predicates do: the cones of the side frames were 5 % of rbg/exact
/// on rational D, callgrind), exactly where these do not decide.
inline std::optional<std::pair<Vec2<ExactQ>, Vec2<ExactQ>>> vector_cone_exact(const Poly<ExactQ>& v1,
                                                                               const Poly<ExactQ>* v2,
                                                                               const std::vector<exact_iv::IvVec>& iv1,
                                                                               const std::vector<exact_iv::IvVec>* iv2) {
  using namespace exact_iv;
  using V = Vec2<ExactQ>;
  const std::size_t m1 = v1.size(), m = m1 + (v2 ? v2->size() : 0);
  if (m == 0) return std::nullopt;
  auto at = [&](std::size_t i) -> const V& { return i < m1 ? v1[i] : (*v2)[i - m1]; };
  auto iv = [&](std::size_t i) -> const IvVec& { return i < m1 ? iv1[i] : (*iv2)[i - m1]; };
  auto is_zero = [&](std::size_t i) { return sgn(at(i).x) == 0 && sgn(at(i).y) == 0; };
  auto sign_cross_iv = [&](std::size_t i, std::size_t j) {
    int s;
    {
      Protect guard;
      s = certain_sign(cross(iv(i), iv(j)));
    }
    return s != 2 ? s : ExactBackend::sign_cross(at(i), at(j));
  };
  auto sign_dot_iv = [&](std::size_t i, std::size_t j) {
    int s;
    {
      Protect guard;
      s = certain_sign(dot(iv(i), iv(j)));
    }
    return s != 2 ? s : ExactBackend::sign_dot(at(i), at(j));
  };
  if (is_zero(0)) return std::nullopt;
  std::size_t a = 0, b = 0;  // the cone [a, b], as vector_cone()
  for (std::size_t k = 1; k < m; ++k) {
    if (is_zero(k)) return std::nullopt;
    const int ca = sign_cross_iv(a, k), cb = sign_cross_iv(k, b);
    if ((ca == 0 && sign_dot_iv(a, k) < 0) || (cb == 0 && sign_dot_iv(k, b) < 0)) return std::nullopt;
    if (ca >= 0 && cb >= 0) continue;
    if (ca < 0) {
      if (cb <= 0) return std::nullopt;
      a = k;
    } else {
      if (ca <= 0) return std::nullopt;
      b = k;
    }
  }
  return std::make_pair(at(a), at(b));
}

/// The side frame of (p, w), or nullopt if the curve is not guardable (Def. 5).
/// Without `with_axis` the axis is left unset (guardability alone).
template <Backend B>
std::optional<SideFrame<B>> side_frame(Poly<typename B::FT> p, std::vector<typename B::FT> w, OPoint choice,
                                       bool with_axis = true) {
  using FT = typename B::FT;
  SideFrame<B> f;
  const std::size_t m = p.size();
  if (w.empty()) w.assign(m, FT(1));
  f.o = o_point<B>(p, choice);
  f.aux.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    // o + 1 (p_i - o) is p_i (the end weights, and every weight of a polynomial piece).
    if constexpr (std::is_same_v<B, ExactBackend>)
      if (w[i] == 1) {
        f.aux.push_back(p[i]);
        continue;
      }
    f.aux.push_back(f.o + w[i] * (p[i] - f.o));
  }
  const Poly<FT> v = control_vectors(p), av = control_vectors(f.aux);
  std::optional<std::pair<Vec2<FT>, Vec2<FT>>> c1, c2, c;
  if constexpr (std::is_same_v<B, ExactBackend>) {
    std::vector<exact_iv::IvVec> iv(v.size()), iav(av.size());
    for (std::size_t i = 0; i < v.size(); ++i) iv[i] = exact_iv::enclose(v[i]);
    for (std::size_t i = 0; i < av.size(); ++i) iav[i] = exact_iv::enclose(av[i]);
    c1 = vector_cone_exact(v, nullptr, iv, nullptr);
    c2 = c1 ? vector_cone_exact(av, nullptr, iav, nullptr) : std::nullopt;
    if (!c1 || !c2) return std::nullopt;
    c = vector_cone_exact(v, &av, iv, &iav);
  } else {
    c1 = vector_cone<B>(v.begin(), v.end());
    c2 = vector_cone<B>(av.begin(), av.end());
    if (!c1 || !c2) return std::nullopt;
    c = vector_cone<B>(v.begin(), v.end(), av.begin(), av.end());
  }
  if (!c) return std::nullopt;
  f.vm = c1->first;
  f.vp = c1->second;
  f.avm = c2->first;
  f.avp = c2->second;
  if (with_axis) f.axis = axis_from_cone<B>(c->first, c->second);
  f.p = std::move(p);
  f.w = std::move(w);
  return f;
}

/// vector_cone() on interval enclosures of the vectors: 1 if the vectors lie
/// in an open half-plane, 0 if not, -1 if the intervals do not decide some
/// step (vector_cone()'s steps, each taken only when its signs are proven).
inline int vector_cone_filtered(const std::vector<exact_iv::IvVec>& v) {
  using namespace exact_iv;
  auto nonzero = [](const IvVec& a) {
    const int sx = certain_sign(a.x), sy = certain_sign(a.y);
    return sx == 1 || sx == -1 || sy == 1 || sy == -1;
  };
  if (v.empty()) return 0;
  Protect guard;
  if (!nonzero(v[0])) return -1;
  std::size_t a = 0, b = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!nonzero(v[i])) return -1;
    const int ca = certain_sign(cross(v[a], v[i])), cb = certain_sign(cross(v[i], v[b]));
    if (ca == 2 || cb == 2) return -1;
    if (ca == 0 || cb == 0) return -1;  // parallel: vector_cone() asks for the dot product
    if (ca > 0 && cb > 0) continue;
    if (ca < 0) {
      if (cb < 0) return 0;
      a = i;
    } else {
      b = i;  // ca > 0 > cb
    }
  }
  return 1;
}

/// side_frame(p, w, choice, false).has_value() for exact numbers, with p
/// and w in the side's order (reversed: the piece's, read backwards): the
/// same cones decided on enclosures of the points, the auxiliary points and
/// the control vectors, exactly where these do not decide.
inline bool guardable_side_exact(const Poly<ExactQ>& c, const std::vector<ExactQ>& w, bool reversed,
                                 OPoint choice) {
  using namespace exact_iv;
  const std::size_t m = c.size();
  auto at = [&](std::size_t i) -> const Vec2<ExactQ>& { return c[reversed ? m - 1 - i : i]; };
  auto weight_one = [&](std::size_t i) { return w.empty() || w[reversed ? m - 1 - i : i] == 1; };
  std::vector<IvVec> P(m), A(m), v(m - 1), av(m - 1), all;
  for (std::size_t i = 0; i < m; ++i) P[i] = enclose(at(i));
  std::vector<Iv> W(m, Iv(1));
  for (std::size_t i = 0; i < m; ++i)
    if (!weight_one(i)) W[i] = enclose(w[reversed ? m - 1 - i : i]);
  {
    Protect guard;
    const IvVec mid = Iv(0.5) * (P[0] + P[m - 1]);
    const IvVec chord = P[m - 1] - P[0];
    const IvVec down{chord.y, -chord.x};  // -perp(p_n - p_0)
    IvVec o = mid;
    switch (choice) {
      case OPoint::p0: o = P[0]; break;
      case OPoint::below_w: o = mid + down; break;
      case OPoint::below_half_w: o = mid + Iv(0.5) * down; break;
      case OPoint::midpoint: break;
    }
    for (std::size_t i = 0; i < m; ++i) A[i] = weight_one(i) ? P[i] : o + W[i] * (P[i] - o);
    for (std::size_t i = 0; i + 1 < m; ++i) v[i] = P[i + 1] - P[i], av[i] = A[i + 1] - A[i];
  }
  // v then av, without the auxiliary vectors that are control vectors exactly
  // (both ends of unit weight): a vector equal to an earlier one lies in the
  // cone that vector_cone() has grown by then and changes nothing.
  all = v;
  for (std::size_t i = 0; i + 1 < m; ++i)
    if (!(weight_one(i) && weight_one(i + 1))) all.push_back(av[i]);
  const int r1 = vector_cone_filtered(v);
  if (r1 == 0) return false;
  const int r2 = r1 < 0 ? -1 : vector_cone_filtered(av);
  if (r2 == 0) return false;
  const int r3 = r2 < 0 ? -1 : vector_cone_filtered(all);
  if (r3 >= 0) return r3 == 1;
  // Undecided: the exact frame.
  Poly<ExactQ> pc(m);
  std::vector<ExactQ> wc;
  for (std::size_t i = 0; i < m; ++i) pc[i] = at(i);
  if (!w.empty())
    for (std::size_t i = 0; i < m; ++i) wc.push_back(w[reversed ? m - 1 - i : i]);
  return side_frame<ExactBackend>(std::move(pc), std::move(wc), choice, false).has_value();
}

/// Of the apexes pts[0 .. count), the one maximising cross(u, .): the binding
/// apex of the common intersection of the translated half-planes.
template <Backend B>
Vec2<typename B::FT> binding_apex(const Vec2<typename B::FT>& u, const Poly<typename B::FT>& pts, std::size_t count) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < count; ++i) {
    // cross(u, a - b) = -((a - b) x u); exact numbers need not construct a - b.
    int sg;
    if constexpr (std::is_same_v<B, ExactBackend>) sg = -ExactBackend::sign_cross_diff(pts[i], pts[best], u);
    else sg = B::sign_cross(u, pts[i] - pts[best]);
    if (sg > 0) best = i;
  }
  return pts[best];
}

/// binding_apex() for exact numbers, on enclosures of the apexes and u
/// (converted once, not once per predicate: the common regions were 5 % of
/// rbg/exact on rational D, callgrind), exactly where these do not decide:
/// the same decisions, the same apex.
inline const Vec2<ExactQ>& binding_apex_exact(const Vec2<ExactQ>& u, const Poly<ExactQ>& pts,
                                              const std::vector<exact_iv::IvVec>& ipts, std::size_t count) {
  using namespace exact_iv;
  const IvVec U = enclose(u);
  std::size_t best = 0;
  for (std::size_t i = 1; i < count; ++i) {
    int sg;
    {
      Protect guard;
      sg = certain_sign(cross(U, ipts[i] - ipts[best]));
    }
    if (sg == 2) sg = -ExactBackend::sign_cross_diff(pts[i], pts[best], u);
    if (sg > 0) best = i;
  }
  return pts[best];
}

/// The four half-planes of R = (cap_i V1_i) cap (cap_i V2_i), i = 0 .. n-1.
template <Backend B>
std::vector<HalfPlane<typename B::FT>> common_region(const SideFrame<B>& f) {
  const std::size_t n = f.p.size() - 1;
  if constexpr (std::is_same_v<B, ExactBackend>) {
    std::vector<exact_iv::IvVec> ip(n), ia(n);
    for (std::size_t i = 0; i < n; ++i) ip[i] = exact_iv::enclose(f.p[i]), ia[i] = exact_iv::enclose(f.aux[i]);
    return {{f.vp, binding_apex_exact(f.vp, f.p, ip, n)},
            {f.vm, binding_apex_exact(f.vm, f.p, ip, n)},
            {f.avp, binding_apex_exact(f.avp, f.aux, ia, n)},
            {f.avm, binding_apex_exact(f.avm, f.aux, ia, n)}};
  }
  return {{f.vp, binding_apex<B>(f.vp, f.p, n)},
          {f.vm, binding_apex<B>(f.vm, f.p, n)},
          {f.avp, binding_apex<B>(f.avp, f.aux, n)},
          {f.avm, binding_apex<B>(f.avm, f.aux, n)}};
}

/// The lowest point in direction `up` of the intersection of half-planes
/// whose recession cones all contain `up` strictly: a vertex (two boundary
/// lines) where every half-plane holds. Exact in K's numbers (ExactBackend,
/// or LazyNumbers: the same decisions).
template <class K = ExactBackend>
std::optional<Vec2<typename K::FT>> lowest_point(const std::vector<HalfPlane<typename K::FT>>& hs,
                                                 const Vec2<typename K::FT>& up) {
  using FT = typename K::FT;
  std::optional<Vec2<FT>> best;
  FT best_h(0);  // set with best (a value: no uninitialised interval)
  for (std::size_t i = 0; i < hs.size(); ++i)
    for (std::size_t j = i + 1; j < hs.size(); ++j) {
      // intersect_lines(): the crossing of the two boundary lines.
      if (K::sign_cross(hs[i].u, hs[j].u) == 0) continue;
      const Vec2<FT> x = hs[i].a + FT(cross(hs[j].a - hs[i].a, hs[j].u) / cross(hs[i].u, hs[j].u)) * hs[i].u;
      // x lies on lines i and j (sign 0 there, exactly; filtered numbers
      // would have to evaluate x in GMP numbers to see it), so only the
      // other half-planes are tested.
      bool inside = true;
      for (std::size_t k = 0; k < hs.size() && inside; ++k)
        if (k != i && k != j && K::sign_cross(hs[k].u, x - hs[k].a) < 0) inside = false;
      if (!inside) continue;
      FT hx = dot(up, x);
      if (!best || K::compare(hx, best_h) < 0) best = x, best_h = std::move(hx);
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
        if (K::sign_cross(g.u, h.a - g.a) < 0) { inside = false; break; }
      if (inside) return h.a;
    }
  return best;
}

/// The lowest point in direction `up` of the intersection of half-planes on
/// the line through `b` in direction `up` (every cross(u, up) > 0, so the
/// line enters the region once and stays in it): b + s up with the smallest
/// s that satisfies every half-plane. Exact in K's numbers.
template <class K = ExactBackend>
std::optional<Vec2<typename K::FT>> lowest_point_on_line(const std::vector<HalfPlane<typename K::FT>>& hs,
                                                         const Vec2<typename K::FT>& up,
                                                         const Vec2<typename K::FT>& b) {
  using FT = typename K::FT;
  std::optional<FT> s;
  for (const auto& h : hs) {
    const FT rate = cross(h.u, up);
    if (K::compare(rate, FT(0)) <= 0) return std::nullopt;  // up not strictly in the recession cone (rounded input only)
    FT sh = FT(-cross(h.u, b - h.a)) / rate;
    if (!s || K::compare(sh, *s) > 0) s = std::move(sh);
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
template <class K = ExactBackend>
std::optional<Vec2<typename K::FT>> tip_base(const std::vector<HalfPlane<typename K::FT>>& hs,
                                             const Poly<typename K::FT>& c, const Vec2<typename K::FT>& d,
                                             const Vec2<typename K::FT>& up) {
  using FT = typename K::FT;
  const auto x = lowest_point<K>(hs, up);
  if (!x) return std::nullopt;
  const std::size_t n = c.size() - 1;
  const FT lo = dot(d, c[0] + c[1]) / FT(2), hi = dot(d, c[n - 1] + c[n]) / FT(2), level = dot(d, *x);
  FT to;
  if (K::compare(level, lo) < 0) to = lo;
  else if (K::compare(level, hi) > 0) to = hi;
  else return x;
  // A point on the bounding line d.b = to, then down or up along `up` to R.
  return lowest_point_on_line<K>(hs, up, *x + FT((to - level) / dot(d, d)) * d);
}

/// lowest_point() with an interval filter: the same point (the first
/// lowest among the vertices where every half-plane holds), with the vertices
/// enclosed in intervals and constructed exactly only where the intervals do
/// not decide (and for the result). A vertex lies exactly on its own two
/// boundary lines, so only the other half-planes are tested.
inline std::optional<Vec2<ExactQ>> lowest_point_filtered(const std::vector<HalfPlane<ExactQ>>& hs,
                                                           const Vec2<ExactQ>& up) {
  using namespace exact_iv;
  using V = Vec2<ExactQ>;
  const std::size_t m = hs.size();
  std::vector<IvVec> U(m), A(m);
  for (std::size_t k = 0; k < m; ++k) U[k] = enclose(hs[k].u), A[k] = enclose(hs[k].a);
  const IvVec UP = enclose(up);
  struct Vertex {
    std::size_t i, j;
    Iv h;                    // up . x, enclosed
    std::optional<V> x;      // exact, when constructed
    std::optional<ExactQ> hx;
  };
  auto exact_x = [&](Vertex& v) -> const V& {
    if (!v.x) v.x = *intersect_lines<ExactBackend>(hs[v.i].a, hs[v.i].u, hs[v.j].a, hs[v.j].u);
    return *v.x;
  };
  auto exact_h = [&](Vertex& v) -> const ExactQ& {
    if (!v.hx) v.hx = dot(up, exact_x(v));
    return *v.hx;
  };
  std::optional<Vertex> best;
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j) {
      if (ExactBackend::sign_cross(hs[i].u, hs[j].u) == 0) continue;  // parallel: intersect_lines() has none
      Vertex v{i, j, Iv(0), std::nullopt, std::nullopt};
      IvVec X;
      {
        Protect guard;
        const Iv s = cross(A[j] - A[i], U[j]) / cross(U[i], U[j]);
        X = A[i] + s * U[i];
        v.h = dot(UP, X);
      }
      bool inside = true;
      for (std::size_t k = 0; k < m && inside; ++k) {
        if (k == i || k == j) continue;
        int sg;
        {
          Protect guard;
          sg = certain_sign(cross(U[k], X - A[k]));
        }
        if (sg == 2) sg = sgn(cross(hs[k].u, exact_x(v) - hs[k].a));
        inside = sg >= 0;
      }
      if (!inside) continue;
      if (!best) {
        best = std::move(v);
        continue;
      }
      int order = certain_order(v.h, best->h);
      if (order == 0) order = cmp(exact_h(v), exact_h(*best)) < 0 ? -1 : 1;
      if (order < 0) best = std::move(v);
    }
  if (!best) return lowest_point(hs, up);  // no vertex: lowest_point()'s parallel case
  return exact_x(*best);
}

/// tip_base() with interval filters: the same point. The slab tests are
/// decided on intervals where they can be; a point on a slab line is found
/// as that line's crossing with the binding half-plane's boundary (when d is
/// perpendicular to `up`, as for the side frame's axis and normal, the line
/// through b in direction `up` of lowest_point_on_line() is the slab line).
inline std::optional<Vec2<ExactQ>> tip_base_filtered(const std::vector<HalfPlane<ExactQ>>& hs,
                                                       const Poly<ExactQ>& c, const Vec2<ExactQ>& d,
                                                       const Vec2<ExactQ>& up) {
  using namespace exact_iv;
  using V = Vec2<ExactQ>;
  const auto x = lowest_point_filtered(hs, up);
  if (!x) return std::nullopt;
  const std::size_t n = c.size() - 1;
  const IvVec D = enclose(d), X = enclose(*x);
  int below, above;  // level < lo, level > hi
  {
    Protect guard;
    const Iv level = dot(D, X);
    below = certain_order(level, dot(D, enclose(c[0]) + enclose(c[1])) / 2);
    above = certain_order(level, dot(D, enclose(c[n - 1]) + enclose(c[n])) / 2);
  }
  std::optional<ExactQ> level_e;
  auto level = [&]() -> const ExactQ& {
    if (!level_e) level_e = dot(d, *x);
    return *level_e;
  };
  auto slab = [&](std::size_t a) { return ExactQ(dot(d, c[a] + c[a + 1]) / 2); };
  if (below == 0) below = cmp(level(), slab(0)) < 0 ? -1 : 1;
  if (below > 0 && above == 0) above = cmp(level(), slab(n - 1)) > 0 ? 1 : -1;
  if (below > 0 && above <= 0) return x;
  const ExactQ to = slab(below < 0 ? 0 : n - 1);
  if (sgn(dot(d, up)) != 0) return lowest_point_on_line(hs, up, *x + ((to - level()) / dot(d, d)) * d);
  // On the slab line {d.y = to}: y_h = a + r u with r = (to - d.a) / (d.u) for each
  // half-plane h = (u, a); the binding one is the highest in `up`.
  for (const auto& h : hs)
    if (ExactBackend::sign_cross(h.u, up) <= 0) return std::nullopt;  // as lowest_point_on_line()
  struct Cross {
    Iv h;
    std::optional<V> y;
  };
  std::vector<Cross> ys(hs.size());
  const Iv TO = enclose(to);
  const IvVec UP = enclose(up);
  for (std::size_t k = 0; k < hs.size(); ++k) {
    const IvVec A = enclose(hs[k].a), U = enclose(hs[k].u);
    Protect guard;
    ys[k].h = dot(UP, A + ((TO - dot(D, A)) / dot(D, U)) * U);
  }
  auto exact_y = [&](std::size_t k) -> const V& {
    if (!ys[k].y) ys[k].y = hs[k].a + ((to - dot(d, hs[k].a)) / dot(d, hs[k].u)) * hs[k].u;
    return *ys[k].y;
  };
  std::size_t top = 0;
  for (std::size_t k = 1; k < hs.size(); ++k) {
    int order = certain_order(ys[k].h, ys[top].h);
    if (order == 0) order = cmp(dot(up, exact_y(k)), dot(up, exact_y(top))) > 0 ? 1 : -1;
    if (order > 0) top = k;
  }
  return exact_y(top);
}

/// tip_base() on B's numbers, decided exactly with filtered numbers
/// (LazyNumbers: intervals, GMP only for ties); the result is the exact
/// point (ExactBackend) or, for a rounding backend, a double within the
/// exact point's interval. (Built from Rationals it was
/// 40 % of rbg/float on rational C.) Any such double is as good as the
/// nearest one: the tip is raised above it by mu w^2/w_hat, and the net built
/// on it is self-checked (Theorem 1's premise) as every float net is.
template <Backend B>
std::optional<Vec2<typename B::FT>> tip_base_of(const std::vector<HalfPlane<typename B::FT>>& hs,
                                                const Poly<typename B::FT>& c, const Vec2<typename B::FT>& d,
                                                const Vec2<typename B::FT>& up) {
  // The tip base in number kind N (IntervalNumbers or LazyNumbers), from the backend's inputs.
  auto in = [&]<class N>() {
    std::vector<HalfPlane<typename N::FT>> e;
    e.reserve(hs.size());
    for (const auto& h : hs) e.push_back({N::of(h.u), N::of(h.a)});
    Poly<typename N::FT> ce;
    ce.reserve(c.size());
    for (const auto& v : c) ce.push_back(N::of(v));
    return tip_base<N>(e, ce, N::of(d), N::of(up));
  };
  if constexpr (!std::is_same_v<B, ExactBackend>) {
    // First in plain intervals: LazyNumbers' decisions and approximations
    // whenever these intervals decide everything (rbg_interval_numbers.hpp).
    using I = IntervalNumbers;
    try {
      const auto x = in.template operator()<I>();
      if (!x) return std::nullopt;
      return Vec2<typename B::FT>{typename B::FT(I::approx(x->x)), typename B::FT(I::approx(x->y))};
    } catch (const IntervalNumbers::Undecided&) {
    } catch (const CGAL::Uncertain_conversion_exception&) {
    }
  }
  using L = LazyNumbers;
  const auto x = in.template operator()<L>();
  if (!x) return std::nullopt;
  if constexpr (std::is_same_v<B, ExactBackend>) return Vec2<ExactQ>{L::exact(x->x), L::exact(x->y)};
  else return Vec2<typename B::FT>{typename B::FT(L::approx(x->x)), typename B::FT(L::approx(x->y))};
}

/// Exact backend: a short tip for Sec. 3.3 (issue 10, backends/short_choices.hpp),
/// or nullopt. The formula's tip low + raise n, lowered by 1/128 of the
/// raise and rounded to a dyadic grid finer than half of its distance (in
/// doubles) to every boundary line of R, to the lines through p_0 and p_n
/// along d, and to the formula's straight sides p_0 tip and p_n tip (so the
/// element lies inside the formula's and heights stay O(w^2), Lemma 7). It
/// is kept only if it lies strictly inside R, strictly above both endpoints
/// along n, in Lemma 7's slab (decided exactly) and is shorter. Those are
/// the properties Sec. 3.3's construction uses of its tip: L between the
/// straight sides' entry into R and the tip exists, q_0 and q_{n-1} lie in
/// the cones, and q_{n-1} follows q_0 along d (the slab lies strictly
/// between p_0 and p_n along d); place_sec33_exact() still checks each and
/// falls back to the formula's tip if one fails.
inline std::optional<Vec2<ExactQ>> short_tip(const std::vector<HalfPlane<ExactQ>>& hs, const Poly<ExactQ>& c,
                                               const Vec2<ExactQ>& d, const Vec2<ExactQ>& nn,
                                               const Vec2<ExactQ>& low, const ExactQ& raise,
                                               const Vec2<ExactQ>& formula) {
  using namespace short_choice;
  const double lx = to_double(low.x), ly = to_double(low.y), nx = to_double(nn.x), ny = to_double(nn.y);
  const double rs = to_double(raise);
  const double tx = lx + (127.0 / 128) * rs * nx, ty = ly + (127.0 / 128) * rs * ny;  // the lowered tip
  const double fx = lx + rs * nx, fy = ly + rs * ny;
  auto dist = [&](double ax, double ay, double ux, double uy) { return distance_to_line(tx, ty, ax, ay, ux, uy); };
  const Vec2<ExactQ>& p0 = c.front();
  const Vec2<ExactQ>& pn = c.back();
  const double p0x = to_double(p0.x), p0y = to_double(p0.y), pnx = to_double(pn.x), pny = to_double(pn.y);
  const double dx = to_double(d.x), dy = to_double(d.y);
  double r = std::min({dist(p0x, p0y, fx - p0x, fy - p0y), dist(pnx, pny, fx - pnx, fy - pny), dist(p0x, p0y, dx, dy),
                       dist(pnx, pny, dx, dy)});
  for (const auto& h : hs) r = std::min(r, dist(to_double(h.a.x), to_double(h.a.y), to_double(h.u.x), to_double(h.u.y)));
  const auto k = grid_for(r / 2);
  if (!k || !std::isfinite(tx) || !std::isfinite(ty)) return std::nullopt;
  auto grid = grid_point_inline(tx, ty, *k);
  if (!grid) return std::nullopt;
  Vec2<ExactQ> t = std::move(*grid);
  if (bits(t) >= bits(formula)) return std::nullopt;
  for (const auto& h : hs)  // strictly inside R: cross(u, t - a) > 0
    if (ExactBackend::sign_cross_diff(t, h.a, h.u) >= 0) return std::nullopt;
  for (const Vec2<ExactQ>* e : {&p0, &pn})
    if (ExactBackend::sign_dot(nn, t - *e) <= 0) return std::nullopt;
  // Lemma 7's slab, decided on enclosures where they prove it (the exact dot
  // products of the long axis with the control points were 4 % of rbg/exact
  // on rational D), exactly otherwise: the same decision.
  const std::size_t n = c.size() - 1;
  int below, above;  // d.t < d.(c_0 + c_1)/2, d.t > d.(c_{n-1} + c_n)/2; 0: undecided
  {
    using namespace exact_iv;
    const IvVec D = enclose(d), T = enclose(t);
    Protect guard;
    const Iv level = dot(D, T);
    below = certain_order(level, dot(D, enclose(c[0]) + enclose(c[1])) / 2);
    above = certain_order(level, dot(D, enclose(c[n - 1]) + enclose(c[n])) / 2);
  }
  if (below < 0 || above > 0) return std::nullopt;
  if (below == 0 || above == 0) {
    const ExactQ level = dot(d, t);
    if (below == 0 && cmp(level, ExactQ(dot(d, c[0] + c[1]) / 2)) < 0) return std::nullopt;
    if (above == 0 && cmp(level, ExactQ(dot(d, c[n - 1] + c[n]) / 2)) > 0) return std::nullopt;
  }
  return t;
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

/// Closed segments ab and cd share a point (exact predicates).
template <Backend B>
bool segments_meet(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b, const Vec2<typename B::FT>& c,
                   const Vec2<typename B::FT>& d) {
  // Boxes strictly apart on an axis: no common point, without the four
  // orientations (most boundary edge pairs of a net are apart; the float
  // backend checks every net's boundary).
  auto apart = [](const auto& p0, const auto& p1, const auto& q0, const auto& q1) {
    const bool p_ord = B::compare(p0, p1) <= 0, q_ord = B::compare(q0, q1) <= 0;
    const auto &p_lo = p_ord ? p0 : p1, &p_hi = p_ord ? p1 : p0, &q_lo = q_ord ? q0 : q1, &q_hi = q_ord ? q1 : q0;
    return B::compare(p_hi, q_lo) < 0 || B::compare(q_hi, p_lo) < 0;
  };
  if (apart(a.x, b.x, c.x, d.x) || apart(a.y, b.y, c.y, d.y)) return false;
  const int o1 = B::orientation(a, b, c), o2 = B::orientation(a, b, d);
  const int o3 = B::orientation(c, d, a), o4 = B::orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  auto on = [](const Vec2<typename B::FT>& p, const Vec2<typename B::FT>& q, const Vec2<typename B::FT>& r) {
    // r on the closed segment pq, given collinear
    return B::compare(std::min(p.x, q.x), r.x) <= 0 && B::compare(r.x, std::max(p.x, q.x)) <= 0 &&
           B::compare(std::min(p.y, q.y), r.y) <= 0 && B::compare(r.y, std::max(p.y, q.y)) <= 0;
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

/// The boundary of a degree-n net (row 0, the side through the corner
/// (0, 0, n), the other side: 3n points in order) is a simple polygon:
/// non-adjacent edges do not meet, adjacent edges meet only at their common
/// point (no fold back along a line), and no two boundary points coincide.
template <Backend B>
bool net_boundary_is_simple(const Vec2<typename B::FT>* net, int n) {
  using V = Vec2<typename B::FT>;
  std::vector<V> poly;
  poly.reserve(std::size_t(3 * n));
  for (int j = 0; j < n; ++j) poly.push_back(net[bernstein_index(n, n - j, j)]);  // row 0: (n-j, j, 0)
  for (int k = 0; k < n; ++k) poly.push_back(net[bernstein_index(n, 0, n - k)]);  // (0, n-k, k)
  for (int i = 0; i < n; ++i) poly.push_back(net[bernstein_index(n, i, 0)]);      // (i, 0, n-i)
  const std::size_t m = poly.size();
  for (std::size_t e = 0; e < m; ++e) {
    const V &a = poly[e], &b = poly[(e + 1) % m];
    if (a == b) return false;
    for (std::size_t f = e + 1; f < m; ++f) {
      const V &c = poly[f], &d = poly[(f + 1) % m];
      const bool next = f == e + 1, prev = (f + 1) % m == e;
      if (next || prev) {
        // Adjacent at b = c (next) or d = a (prev): the other ends must not
        // lie on the shared edge's line behind the common point.
        const V &p = next ? a : c, &q = next ? b : a, &r = next ? d : b;  // p -> q -> r
        if (B::orientation(p, q, r) == 0 && B::sign_dot(q - p, r - q) < 0) return false;
        continue;
      }
      if (segments_meet<B>(a, b, c, d)) return false;
    }
  }
  return true;
}

/// The RBG premise checked on a net as built (exact predicates on its own
/// numbers): the homogeneous map p* is injective by the argument of Lemma 4
/// when the top views of its control vectors relative to o (the auxiliary
/// net o + w_ij (p_ij - o)) satisfy the sector premise of BG Prop. 3.9, and h
/// is injective on it (Lemmas 5-6) when h(N), the control net, is a simple
/// triangulation: all its triangles positively oriented (a local
/// homeomorphism of the triangle) and its boundary a simple polygon (the
/// curve's control polygon and the two straight sides; a locally injective
/// map of a disk with a simple boundary is injective). Orientation alone
/// admits nets that wind over themselves.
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
  return net_boundary_is_simple<B>(net, n);
}

/// The net of a Sec. 3.3 placement in exact numbers: the same points as
/// complete_curved_net() (the intersections of the columns K_i through q_i
/// parallel to p_0 o with the rows through h_m parallel to d), in closed
/// form. The second row is q_i = ((n-1-i) q_0 + i q_{n-1}) / (n-1) on L (the
/// placement's q, or only its ends when not `q_complete`),
/// which is parallel to d, with q_0 on p_0 o and q_{n-1} on p_n o. In the
/// triangle o, q_0, q_{n-1}, the column through q_m meets p_n o at
/// h_m = (m q_{n-1} + (n-1-m) o) / (n-1) (intercept theorem), and the row
/// through h_m meets the column through q_i at h_m + (q_i - q_m) (rows and
/// the second row are parallel), so
///   x_{i,m} = (i q_{n-1} + (m-i) q_0 + (n-1-m) o) / (n-1),  0 <= i <= m <= n-1,
/// stored as p_{i, n-m} (x_{0,0} = o, x_{i,n-1} = q_i, x_{m,m} = h_m). It
/// fails exactly where complete_curved_net() does: when K_i is parallel to
/// p_n o or to d (n >= 3), which the placement's own checks already exclude.
inline bool sec33_net_exact(const Poly<ExactQ>& c, const Vec2<ExactQ>& o, const Vec2<ExactQ>& d,
                            const std::vector<Vec2<ExactQ>>& q, bool q_complete, Vec2<ExactQ>* net) {
  const int n = int(c.size()) - 1;
  auto put = [&](int i, int j, const Vec2<ExactQ>& v) { net[bernstein_index(n, n - i - j, i)] = v; };
  for (int i = 0; i <= n; ++i) put(i, 0, c[i]);
  if (n == 1) {
    put(0, 1, o);
    return true;
  }
  // e_po x e_pn = (o - p_0) x (o - p_n) = orientation(o, p_0, p_n).
  if (n >= 3 && (ExactBackend::orientation(o, c.front(), c.back()) == 0 ||
                 ExactBackend::sign_cross_diff(o, c.front(), d) == 0))
    return false;
  const Vec2<ExactQ>& q0 = q.front();
  const Vec2<ExactQ>& ql = q.back();
  const long k = n - 1;
  put(0, n, o);
  // The points to build (i, m) and their coefficients (ql, q0, o) / k.
  std::vector<std::pair<int, int>> at;
  std::vector<std::array<long, 3>> coef;
  for (int i = 0; i < n; ++i) {
    if (q_complete || i == 0 || i == n - 1) put(i, 1, q[std::size_t(i)]);
    else at.push_back({i, n - 1}), coef.push_back({i, k - i, 0});  // q_i, as place_sec33_exact()
  }
  for (int m = 1; m < n - 1; ++m)
    for (int i = 0; i <= m; ++i) at.push_back({i, m}), coef.push_back({i, m - i, k - m});
  std::vector<Vec2<ExactQ>> x(coef.size());
  const ExactQ fk(k);
  for (std::size_t t = 0; t < coef.size(); ++t) {
    const ExactQ a(coef[t][0]), b(coef[t][1]), e(coef[t][2]);
    x[t] = {(a * ql.x + b * q0.x + e * o.x) / fk, (a * ql.y + b * q0.y + e * o.y) / fk};
  }
  for (std::size_t t = 0; t < at.size(); ++t) put(at[t].first, n - at[t].second, x[t]);
  return true;
}

/// The net of an App. A placement in exact numbers: the same points as
/// complete_curved_net() (columns through q_i parallel to p_0 tip, rows
/// through h_m parallel to L), without its line intersections. App. A puts
/// every q_i on L, q_0 on the line p_0 tip and q_{n-1} on the line p_n tip
/// (the tip is where those lines meet, rbg_appendix_placement.hpp), so in the
/// triangle tip, q_0, q_{n-1} the column through q_m (parallel to tip - q_0)
/// meets p_n tip at h_m = q_{n-1} + r_m (tip - q_{n-1}), r_m = (s_{n-1} - s_m) /
/// (s_{n-1} - s_0) with s a coordinate along L (intercept theorem), and the
/// row through h_m meets the column through q_i at h_m + (q_i - q_m) (rows
/// parallel to L, columns parallel to each other). Exact: the same
/// rationals. The line intersections were a tenth of rbg-conepair/exact on
/// rational D. False if q_0 and q_{n-1} coincide (not an App. A placement).
inline bool appendix_net_exact(const Poly<ExactQ>& c, const Vec2<ExactQ>& tip, const std::vector<Vec2<ExactQ>>& q,
                               Vec2<ExactQ>* net) {
  using V = Vec2<ExactQ>;
  const int n = int(c.size()) - 1;
  if (n < 2 || q.size() != std::size_t(n)) return false;
  auto put = [&](int i, int j, const V& v) { net[bernstein_index(n, n - i - j, i)] = v; };
  const V& q0 = q.front();
  const V& ql = q.back();
  const bool use_x = sgn(ExactQ(ql.x - q0.x)) != 0;
  auto s = [&](const V& v) -> const ExactQ& { return use_x ? v.x : v.y; };
  const ExactQ span = s(ql) - s(q0);
  if (sgn(span) == 0) return false;
  for (int i = 0; i <= n; ++i) put(i, 0, c[std::size_t(i)]);
  const V up = tip - ql;
  std::vector<V> h(static_cast<std::size_t>(n));
  h[0] = tip;
  h[std::size_t(n - 1)] = ql;
  for (int m = 1; m <= n - 2; ++m) {
    const ExactQ r = (s(ql) - s(q[std::size_t(m)])) / span;
    h[std::size_t(m)] = V(ExactQ(ql.x + r * up.x), ExactQ(ql.y + r * up.y));
  }
  // x_{i,m} for 0 <= i <= m <= n-1, stored as p_{i, n-m} (complete_curved_net()'s layout).
  for (int m = 0; m <= n - 1; ++m)
    for (int i = 0; i <= m; ++i) {
      if (i == m) put(i, n - m, h[std::size_t(m)]);
      else if (m == n - 1) put(i, n - m, q[std::size_t(i)]);
      else {
        const V& qi = q[std::size_t(i)];
        const V& qm = q[std::size_t(m)];
        const V& hm = h[std::size_t(m)];
        put(i, n - m, V(ExactQ(hm.x + (qi.x - qm.x)), ExactQ(hm.y + (qi.y - qm.y))));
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
      if constexpr (std::is_same_v<B, ExactBackend>) {
        if (!rbg::guardable_side_exact(p.c, p.w, side == 1, ctx.o_point)) return false;
        continue;
      }
      const bool ok = side == 0 ? rbg::side_frame<B>(p.c, p.w, ctx.o_point, false).has_value()
                                : rbg::side_frame<B>(reversed(p.c), std::vector<FT>(p.w.rbegin(), p.w.rend()),
                                                     ctx.o_point, false)
                                      .has_value();
      if (!ok) return false;
    }
    return true;
  }

  /// The tip and the second row of one side (Sec. 3.3), or the reason.
  using Placement = SidePlacement<FT>;

  /// rbg: Sec. 3.3. App. A: the lower of App. A's best candidate
  /// (rbg_appendix_placement.hpp) and Sec. 3.3's placement, which lies in
  /// the common intersection of all cones and so is an admissible App. A
  /// placement too (App. A seeks the minimum-height element; its candidate
  /// levels can miss Sec. 3.3's, e.g. on a symmetric arch, or be empty).
  /// Without `full_q`, an exact Sec. 3.3 placement may leave q_1 .. q_{n-2}
  /// to the net (q_complete false: make_guarded() needs only the tip).
  static std::optional<Placement> place(const rbg::SideFrame<B>& f, const Piece<B>& p, const Context& ctx,
                                        bool full_q = true) {
    auto sec33 = place_sec33(f, p, ctx, full_q);
    if constexpr (Id != ConstructionId::rbg) {
      const FT w0 = B::norm(f.p.front() - f.p.back());
      const FT delta = ctx.mu * (w0 * w0 / p.w_hat);
      const bool vis = Id == ConstructionId::rbg_visibility;
      // Filtered numbers decide exactly and evaluate in GMP only ties (and,
      // for the exact backend, the winning placement): the exact placement's
      // numbers, or doubles within their intervals (lazy_numbers.hpp). The
      // exact backend places in the unnormalised chord frame (delta / w =
      // mu w / w_hat: the same rationals, rbg_appendix_placement.hpp).
      std::optional<FT> delta_per_w;
      if constexpr (std::is_same_v<B, ExactBackend>) delta_per_w = ctx.mu * (w0 / p.w_hat);
      const auto lazy_row = rbg::place_appendix_lazy<B>(f, delta, vis, delta_per_w ? &*delta_per_w : nullptr);
      const V& n = f.axis.n;
      auto lower = [&](const V& tip) { return !sec33 || B::compare(dot(n, tip), dot(n, sec33->tip)) < 0; };
      // Exact: decided on the lazy numbers, so that only a placement that
      // wins is evaluated in GMP (App. A's tip lost to Sec. 3.3's in about
      // 40 % of the placements on rational C; issue 9). Rounding backends
      // compare the doubles they would keep.
      std::optional<rbg::SecondRow<B>> row;
      if (lazy_row) {
        if constexpr (std::is_same_v<B, ExactBackend>) {
          using L = LazyNumbers;
          if (!sec33 || L::compare(dot(L::of(n), lazy_row->tip), L::of(dot(n, sec33->tip))) < 0)
            row = rbg::placement_in<B>(*lazy_row);
        } else if (auto r = rbg::placement_in<B>(*lazy_row); lower(r.tip)) {
          row = std::move(r);
        }
      }
      // A rounding backend keeps App. A's doubles only if their net meets
      // the premise of Theorem 1 (q_i can lie within rounding of a narrow
      // trimmed segment's ends). Both backends keep an App. A net only if
      // the det J bound (shared with the verifier, BG App. A.1) certifies it
      // regular, up to the degree the bound is affordable at: on rational A,
      // 7 of 765 rbg-conepair nets that met the premise as checked here
      // (Lemma 4 sectors, Lemmas 5-6 simple net) were certified irregular by
      // the verifier (det J < 0 near a corner of the curve edge; docs/design.md).
      // The net built here is kept with the placement: step (4) needs the
      // same net (same points, rows and q), and building it again from its
      // line intersections was a tenth of rbg-conepair/exact on rational D.
      auto acceptable = [&](Placement& x) {
        const int deg = int(f.p.size()) - 1;
        std::vector<V> net(triangle_point_count(deg));
        std::vector<FT> w;
        if (!build_net(f, x, net.data(), w)) return false;
        if (!std::is_same_v<B, ExactBackend> && !rbg::satisfies_rbg_premise<B>(net.data(), w.data(), deg, f.o))
          return false;
        std::string where;
        if (deg > float_fallback::kMaxCertifiedDegree ||
            float_fallback::det_certificate(net.data(), w.data(), deg, where) == 1) {
          x.net = std::move(net);
          return true;
        }
        if (ctx.appendix_uncertified_placements) ++*ctx.appendix_uncertified_placements;
        return false;
      };
      if (row) {
        Placement pl{row->tip, std::move(row->q), row->d};
        if (acceptable(pl)) return pl;
        // Rounding backends: else the exact placement rounded once (every
        // q_i inside by a margin of order delta), counted; else Sec. 3.3's,
        // which is admissible too.
        if constexpr (!std::is_same_v<B, ExactBackend>) {
          if (ctx.appendix_exact_placements) ++*ctx.appendix_exact_placements;
          if (auto ex = rbg::place_appendix_exactly<B>(f, delta, vis)) {
            Placement pe{ex->tip, std::move(ex->q), ex->d};
            if (lower(pe.tip) && acceptable(pe)) return pe;
          }
        }
      }
      if (sec33 && f.p.size() > 2 && ctx.sec33_placements) ++*ctx.sec33_placements;
    }
    return sec33;
  }

  static std::optional<Placement> place_sec33(const rbg::SideFrame<B>& f, const Piece<B>& p, const Context& ctx,
                                              bool full_q = true) {
    if constexpr (std::is_same_v<B, ExactBackend>) return place_sec33_exact(f, p, ctx, full_q);
    else return place_sec33_reference(f, p, ctx);
  }

  /// Sec. 3.3's placement as written (the float backend's; for exact
  /// numbers place_sec33_exact() computes the same placement faster).
  static std::optional<Placement> place_sec33_reference(const rbg::SideFrame<B>& f, const Piece<B>& p,
                                                        const Context& ctx) {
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
    pl.sec33 = true;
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

  /// The placement make_guarded() kept for this side, if made in the same context.
  static const Placement* kept_placement(const Piece<B>& p, int side, const Context& ctx) {
    const auto& kept = p.placement[std::size_t(side)];
    if (!kept || kept->o_point != int(ctx.o_point) || B::compare(kept->mu, ctx.mu) != 0) return nullptr;
    return &*kept;
  }

  /// place_sec33() in exact numbers, the same placement computed with fewer
  /// and shorter operations: the decisions (which vertex of R is lowest,
  /// the slab, an endpoint's excess, which half-plane the straight sides
  /// enter R through, the sign checks) are taken on interval enclosures where
  /// these prove them and on the exact numbers otherwise; L's level, the
  /// simplest rational between the higher entry point and the tip, is the
  /// simplest rational between the enclosures' outer bounds whenever that
  /// lies between their inner bounds (it is then the simplest of every
  /// interval in between); the points are built exactly: the tip,
  /// q_0 = p_0 + t_0 (tip - p_0) with t_0 = (level - n.p_0) / (n.tip - n.p_0)
  /// (and q_{n-1} alike), and q_i = ((n-1-i) q_0 + i q_{n-1}) / (n-1).
  static std::optional<Placement> place_sec33_exact(const rbg::SideFrame<B>& f, const Piece<B>& p,
                                                    const Context& ctx, bool full_q = true) {
    if (ctx.short_choices)
      if (auto pl = place_sec33_exact_with(f, p, ctx, full_q, true)) return pl;
    return place_sec33_exact_with(f, p, ctx, full_q, false);
  }
  /// With `short_tip`: the tip of rbg::short_tip() when it has one (issue 10).
  static std::optional<Placement> place_sec33_exact_with(const rbg::SideFrame<B>& f, const Piece<B>& p,
                                                         const Context& ctx, bool full_q, bool short_tip) {
    using namespace exact_iv;
    const int n = int(f.p.size()) - 1;
    const V& p0 = f.p.front();
    const V& pn = f.p.back();
    const V& d = f.axis.d;
    const V& nn = f.axis.n;
    const auto hs = rbg::common_region<B>(f);
    const auto low = rbg::tip_base_filtered(hs, f.p, d, nn);
    if (!low) return std::nullopt;
    const FT w = B::norm(p0 - pn);
    Placement pl;
    pl.sec33 = true;
    FT raise = ctx.mu * (w * w / p.w_hat);
    const IvVec NN = enclose(nn), LOW = enclose(*low);
    std::optional<FT> base, nn2;
    for (const V* e : {&p0, &pn}) {
      int sg;
      {
        Protect guard;
        sg = certain_sign(dot(NN, enclose(*e) - LOW));
      }
      if (sg == 2 || sg > 0) {
        if (!base) base = dot(nn, *low), nn2 = dot(nn, nn);
        const FT over = dot(nn, *e) - *base;
        if (sgn(over) > 0) raise = raise + over / *nn2;
      }
    }
    pl.tip = *low + raise * nn;
    if (short_tip)  // else the formula's (a later check failing with it: the caller retries with the formula's)
      if (auto t = rbg::short_tip(hs, f.p, d, nn, *low, raise, pl.tip)) pl.tip = std::move(*t);
    if (n == 1) return pl;
    const IvVec TIP = enclose(pl.tip);
    // L's level: the entry points' levels n.from + s_max n.(tip - from) and the tip's, enclosed.
    std::optional<FT> level;
    {
      Iv lo(0), hi(0);
      bool first = true;
      for (const V* from : {&p0, &pn}) {
        const IvVec F = enclose(*from);
        Iv s_max(0), lev(0);
        for (const auto& h : hs) {
          const IvVec U = enclose(h.u), A = enclose(h.a);
          Iv h0, rate;
          int s0, sr;
          {
            Protect guard;
            h0 = cross(U, F - A);
            s0 = certain_sign(h0);
          }
          if (s0 == 2) s0 = -ExactBackend::sign_cross_diff(*from, h.a, h.u);
          if (s0 >= 0) continue;
          {
            Protect guard;
            rate = cross(U, TIP - F);
            sr = certain_sign(rate);
          }
          if (sr == 2) sr = -ExactBackend::sign_cross_diff(pl.tip, *from, h.u);
          if (sr <= 0) continue;
          Protect guard;
          s_max = max(s_max, -h0 / rate);
        }
        {
          Protect guard;
          lev = dot(NN, F) + s_max * dot(NN, TIP - F);
          lo = first ? lev : max(lo, lev);
          hi = dot(NN, TIP);
        }
        first = false;
      }
      if (certain_order(lo, hi) < 0) {
        const Rational outer = simplest_between(rational_from_double(lo.inf()), rational_from_double(hi.sup()));
        if (cmp(outer, rational_from_double(lo.sup())) > 0 && cmp(outer, rational_from_double(hi.inf())) < 0)
          level = outer;
      }
    }
    if (!level) {  // undecided on the enclosures: as place_sec33()
      const V e0 = rbg::entry_point<B>(hs, p0, pl.tip), e1 = rbg::entry_point<B>(hs, pn, pl.tip);
      FT lo = dot(nn, e0);
      if (B::compare(dot(nn, e1), lo) > 0) lo = dot(nn, e1);
      const FT hi = dot(nn, pl.tip);
      if (B::compare(lo, hi) >= 0) return std::nullopt;
      level = B::between(lo, hi);
    }
    // den_e = n.(tip - e) > 0 for both straight sides.
    for (const V* e : {&p0, &pn}) {
      int sg;
      {
        Protect guard;
        sg = certain_sign(dot(NN, TIP - enclose(*e)));
      }
      if (sg == 2) sg = sgn(dot(nn, pl.tip - *e));
      if (sg <= 0) return std::nullopt;
    }
    // q = e + t (tip - e), t = (level - n.e) / n.(tip - e); the height
    // n.(tip - p_0) is that denominator of p_0's side.
    auto on_side = [&](const V& e, FT* height) {
      const V delta = pl.tip - e;
      const FT nd = dot(nn, delta);
      const FT t = (*level - dot(nn, e)) / nd;
      if (height) *height = nd;
      return V(FT(e.x + t * delta.x), FT(e.y + t * delta.y));
    };
    pl.q.resize(std::size_t(n));
    V& q0 = pl.q.front();
    V& ql = pl.q.back();
    FT height;
    q0 = on_side(p0, &height);
    ql = on_side(pn, nullptr);
    pl.height = std::move(height);
    int sg;
    {
      Protect guard;
      sg = certain_sign(dot(enclose(d), enclose(ql) - enclose(q0)));
    }
    if (sg == 2) sg = sgn(dot(d, ql - q0));
    if (sg <= 0) return std::nullopt;
    if (n > 2 && full_q) {
      // q_i = (i q_{n-1} + (n-1-i) q_0) / (n-1) (Sec. 3.3: evenly along L).
      const FT k(n - 1);
      for (int i = 1; i < n - 1; ++i) {
        const FT a(i), b(n - 1 - i);
        pl.q[std::size_t(i)] = V(FT((a * ql.x + b * q0.x) / k), FT((a * ql.y + b * q0.y) / k));
      }
    }
    pl.q_complete = full_q || n <= 2;
    return pl;
  }

  static bool make_guarded(Piece<B>& p, const Context& ctx) {
    std::vector<V> pts(p.c.begin(), p.c.end());
    p.placement = {};
    p.height = FT(0);
    bool have_normal = false;
    for (int side = 0; side < 2; ++side) {
      if (!(side == 0 ? p.guard_left : p.guard_right)) continue;
      const auto f = frame(p, side, ctx);
      if (!f) return false;
      auto pl = place(*f, p, ctx, false);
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
        p.height = p.height + (pl->height ? *pl->height : FT(dot(f->axis.n, pl->tip - f->p.front())));
      } else {
        const V chord = f->p.back() - f->p.front();
        FT h = cross(chord, pl->tip - f->p.front()) / B::norm(chord);
        if (B::compare(h, FT(0)) < 0) h = -h;
        p.height = p.height + h;
      }
      pts.push_back(pl->tip);
      Placement& kept = p.placement[std::size_t(side)].emplace(std::move(*pl));
      kept.d = f->axis.d;
      kept.o = f->o;
      kept.mu = ctx.mu;
      kept.o_point = int(ctx.o_point);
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
    bool built = false;
    if constexpr (std::is_same_v<B, ExactBackend>)  // an App. A placement (rows along its chord frame's L)
      if (pl.rows && !pl.sec33) built = rbg::appendix_net_exact(f.p, pl.tip, pl.q, net);
    if (!built && !complete_curved_net<B>(f.p, pl.tip, pl.rows ? *pl.rows : f.axis.d, pl.q, net)) return false;
    weights.assign(triangle_point_count(n), FT(1));
    for (int j = 0; j <= n; ++j) weights[bernstein_index(n, n - j, j)] = f.w[std::size_t(j)];
    return true;
  }

  /// Step (4): the net of one side, from the placement make_guarded() kept
  /// (the same numbers as a rebuilt one: same piece, same context), else built.
  static std::string element(const Piece<B>& p, int side, const Context& ctx, V* net, FT* weights, bool self_check) {
    std::optional<Placement> built;
    const Placement* pl = kept_placement(p, side, ctx);
    if (!pl) {
      const auto f = frame(p, side, ctx);
      if (!f) return "is not guardable (RBG Def. 5) on this side";
      built = place(*f, p, ctx);
      if (!built) return "has a degenerate construction (the region of the second row is empty or the tip not above "
                         "it: possible only through rounding)";
      built->d = f->axis.d;
      built->o = f->o;
      pl = &*built;
    }
    // The side's control points and weights (side_frame()'s, without the cones).
    const Poly<FT> c = side == 0 ? p.c : reversed(p.c);
    std::vector<FT> w = side == 0 ? p.w : std::vector<FT>(p.w.rbegin(), p.w.rend());
    if (w.empty()) w.assign(c.size(), FT(1));
    const int n = int(c.size()) - 1;
    bool net_ok;
    if (pl->net.size() == triangle_point_count(n)) {  // built and checked by place() (App. A)
      std::copy(pl->net.begin(), pl->net.end(), net);
      net_ok = true;
    } else if constexpr (std::is_same_v<B, ExactBackend>) {
      net_ok = pl->sec33 && n >= 2 ? rbg::sec33_net_exact(c, pl->tip, pl->d, pl->q, pl->q_complete, net)
                                   : complete_curved_net<B>(c, pl->tip, pl->rows ? *pl->rows : pl->d, pl->q, net);
    } else {
      net_ok = complete_curved_net<B>(c, pl->tip, pl->rows ? *pl->rows : pl->d, pl->q, net);
    }
    if (!net_ok) return "has a degenerate net construction: two of its lines are parallel";
    // Theorem 1 conditions 1 and 2: row 0 carries the curve's weights, every other weight is 1.
    const std::size_t m = triangle_point_count(n);
    std::vector<FT> local(m, FT(1));
    for (int j = 0; j <= n; ++j) local[bernstein_index(n, n - j, j)] = w[std::size_t(j)];
    if (weights) std::copy(local.begin(), local.end(), weights);
    if (self_check && !rbg::satisfies_rbg_premise<B>(net, local.data(), n, pl->o))
      return "violates the premise of RBG Theorem 1 (Lemma 4 sectors, or Lemma 6: net triangles not all positively "
             "oriented or net boundary not simple)";
    return "";
  }
};

}  // namespace bguard
