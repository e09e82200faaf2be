// Guard points, guarding triangles and envelopes (BG Sec. 3.2, Defs. 3.3-3.5).
#pragma once

#include <array>
#include <optional>
#include <type_traits>

#include "backends/curve_axis.hpp"
#include "backends/float_fallback.hpp"

namespace bguard {

/// Intersection of the lines p + s*u and q + t*v, or nullopt if parallel
/// (decided exactly). The point is constructed in B::FT; in doubles only
/// where the rounded divisor can be trusted (float_fallback.hpp), otherwise
/// exactly from the doubles and rounded to nearest: "not parallel" is decided
/// on the exact cross product, which can be 2^-42 where the rounded one is 0.
template <Backend B>
std::optional<Vec2<typename B::FT>> intersect_lines(const Vec2<typename B::FT>& p, const Vec2<typename B::FT>& u,
                                                   const Vec2<typename B::FT>& q, const Vec2<typename B::FT>& v) {
  using FT = typename B::FT;
  if (B::sign_cross(u, v) == 0) return std::nullopt;
  if constexpr (std::is_same_v<FT, double>)
    if (!float_fallback::intersection_vouched(u, v)) return float_fallback::exact_intersection(p, u, q, v);
  const FT s = cross(q - p, v) / cross(u, v);
  return p + s * u;
}

/// The guard of the left side of a guardable curve (Sec. 3.2):
/// x = L^+ cap L^-, with L^+ through p_0 along s^+ and L^- through p_n along
/// s^- (the midpoint of p_0 p_n when they are parallel, i.e. the curve is
/// straight), and o = x + mu (w^2 / w_hat) n with w = |p_0 - p_n|.
/// The right side's guard is this construction applied to the reversed curve.
template <Backend B>
struct SideGuard {
  CurveAxis<B> axis;
  Vec2<typename B::FT> x, o;
};

/// The paper's guard point o = x + mu (w^2 / w_hat) n (Sec. 3.2) of a side
/// guard whose x and axis are set (1-norm width w, BG Sec. 3.7).
template <Backend B>
Vec2<typename B::FT> paper_guard_point(const SideGuard<B>& g, const Poly<typename B::FT>& c, const typename B::FT& mu,
                                       const typename B::FT& w_hat) {
  using FT = typename B::FT;
  const FT w = B::norm(c.front() - c.back());
  return g.x + (mu * (w * w / w_hat)) * g.axis.n;
}

/// The guard's base x = L^+ cap L^- of the left side of c (Sec. 3.2), or
/// the midpoint of p_0 p_n when the lines are parallel (a straight curve).
template <Backend B>
Vec2<typename B::FT> guard_base(const Poly<typename B::FT>& c, const CurveAxis<B>& ax) {
  using FT = typename B::FT;
  if (auto x = intersect_lines<B>(c.front(), ax.s_plus, c.back(), ax.s_minus)) return *x;
  return (c.front() + c.back()) / FT(2);
}

/// Without `with_o` only x is computed (the exact backend first tries a
/// short guard, piece.hpp's short_guard(), and computes o only if that
/// fails); without `with_x` neither (short_guard() needs x only in doubles,
/// make_guarded() computes it exactly where the envelope or the formula
/// needs it).
template <Backend B>
SideGuard<B> left_guard(const Poly<typename B::FT>& c, const CurveAxis<B>& ax, const typename B::FT& mu,
                        const typename B::FT& w_hat, bool with_o = true, bool with_x = true) {
  SideGuard<B> g{ax, {}, {}};
  if (with_x || with_o) g.x = guard_base<B>(c, ax);
  if (with_o) g.o = paper_guard_point<B>(g, c, mu, w_hat);
  return g;
}

template <class FT>
Poly<FT> reversed(const Poly<FT>& c) { return Poly<FT>(c.rbegin(), c.rend()); }

/// Envelope height |n.(o_l - o_r)| (Sec. 3.4, Remark "envelope size"), used to
/// pick which of two conflicting curves to bisect.
template <Backend B>
typename B::FT envelope_height(const SideGuard<B>& left, const SideGuard<B>& right) {
  using std::abs;
  return abs(dot(left.axis.n, left.o - right.o));
}

}  // namespace bguard
