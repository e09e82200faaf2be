// Exact envelope conflict test for step (2) of BG Sec. 3.4: do two envelopes
// intersect anywhere except at the curves' shared endpoints?
//
// Envelopes are convex (Def. 3.5: the parallelogram spanned by s^+ and s^-
// at p_0 and p_n, with its two far corners pushed outward by the guard
// offset, keeps inner angles < pi at p_0 and p_n). For convex polygons:
//  * no shared endpoint: disjoint iff some edge of one has the other strictly
//    on its outer side (2D separating-axis theorem for closed convex sets);
//  * one shared endpoint v (a vertex of both): P cap Q = {v} iff the two
//    tangent cones at v meet only in v (P lies in v + cone_P);
//  * two shared endpoints: the chord between them lies in both, a conflict.
// All decisions use the backend's exact predicates.
#pragma once

#include <array>
#include <initializer_list>
#include <vector>

#include "backends/backend_concept.hpp"

namespace bguard {

/// A convex envelope polygon, counter-clockwise, of any size (BG Def. 3.5:
/// four corners; RBG: the convex hull of the control polygon and the tips).
/// `end0`, `end1` are the positions of the curve endpoints p_0 and p_n among
/// the vertices, or -1 when an endpoint is not a strictly convex vertex (then
/// a shared endpoint cannot be certified and counts as a conflict). May contain
/// collinear vertices.
template <class FT>
struct Envelope {
  std::vector<Vec2<FT>> v;
  int end0 = 0, end1 = 2;

  Envelope() = default;
  /// The BG four-corner form [p_0, o_r, p_n, o_l].
  Envelope(std::initializer_list<Vec2<FT>> pts) : v(pts) {}
  Envelope(std::vector<Vec2<FT>> pts, int e0, int e1) : v(std::move(pts)), end0(e0), end1(e1) {}
  std::size_t size() const { return v.size(); }
  const Vec2<FT>& operator[](std::size_t k) const { return v[k]; }
  auto begin() const { return v.begin(); }
  auto end() const { return v.end(); }
  Envelope(const Envelope&) = default;
  Envelope(Envelope&&) noexcept = default;
  Envelope& operator=(const Envelope&) = default;
  Envelope& operator=(Envelope&&) noexcept = default;
};

namespace detail {

template <Backend B>
bool strictly_outside_some_edge(const Envelope<typename B::FT>& p, const Envelope<typename B::FT>& q) {
  const std::size_t m = p.size();
  for (std::size_t e = 0; e < m; ++e) {
    const auto& a = p[e];
    const auto& b = p[(e + 1) % m];
    if (a == b) continue;
    bool all_right = true;
    for (const auto& v : q)
      if (B::orientation(a, b, v) >= 0) { all_right = false; break; }
    if (all_right) return true;
  }
  return false;
}

/// Is ray r inside the closed cone from c1 counter-clockwise to c2 (angle in (0, pi))?
template <Backend B>
bool ray_in_cone(const Vec2<typename B::FT>& r, const Vec2<typename B::FT>& c1, const Vec2<typename B::FT>& c2) {
  return B::sign_cross(c1, r) >= 0 && B::sign_cross(r, c2) >= 0;
}

}  // namespace detail

/// True iff envelopes `p` and `q` intersect in a point other than a shared
/// curve endpoint (p's p_0, p_n vs q's).
template <Backend B>
bool envelopes_conflict(const Envelope<typename B::FT>& p, const Envelope<typename B::FT>& q) {
  int pv = -1, qv = -1, shared = 0;
  for (int i : {p.end0, p.end1})
    for (int j : {q.end0, q.end1})
      if (i >= 0 && j >= 0 && p[std::size_t(i)] == q[std::size_t(j)]) { ++shared; pv = i; qv = j; }
  if (shared >= 2) return true;
  // No certified shared vertex: an endpoint that is not a strict vertex of
  // its envelope but lies in the other one is a touching point, and the
  // separating-edge test reports it as a conflict.
  if (shared == 0)
    return !detail::strictly_outside_some_edge<B>(p, q) && !detail::strictly_outside_some_edge<B>(q, p);
  // Tangent cones at the shared vertex v: from (next - v) counter-clockwise to (prev - v).
  const std::size_t mp = p.size(), mq = q.size();
  const auto& v = p[std::size_t(pv)];
  const auto p1 = p[(std::size_t(pv) + 1) % mp] - v, p2 = p[(std::size_t(pv) + mp - 1) % mp] - v;
  const auto q1 = q[(std::size_t(qv) + 1) % mq] - v, q2 = q[(std::size_t(qv) + mq - 1) % mq] - v;
  // A cone that is not strictly convex cannot be certified: treat as conflict.
  if (B::sign_cross(p1, p2) <= 0 || B::sign_cross(q1, q2) <= 0) return true;
  return detail::ray_in_cone<B>(p1, q1, q2) || detail::ray_in_cone<B>(p2, q1, q2) ||
         detail::ray_in_cone<B>(q1, p1, p2) || detail::ray_in_cone<B>(q2, p1, p2);
}

/// An envelope's vertices as enclosing double intervals (from B::to_interval),
/// computed once per piece: the floating-point filter of the envelope test.
struct EnvelopeIntervals {
  std::vector<std::array<double, 4>> v;  ///< per vertex: x_lo, x_hi, y_lo, y_hi
};

/// Filter stage of the envelope test (geogram style, on the whole predicate):
/// true only if interval arithmetic *proves* that some edge of one envelope
/// has the other strictly on its outer side, i.e. the envelopes are disjoint.
/// False means "not proven" and the exact test must decide. Never proves
/// anything for envelopes that share a vertex (their orientation there is 0).
bool certainly_separated(const EnvelopeIntervals& p, const EnvelopeIntervals& q);

}  // namespace bguard
