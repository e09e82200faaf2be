// Guardability (BG Def. 3.1) and the curve axis (Def. 3.4).
//
// A curve is guardable iff some direction d has d.s_i > 0 for all control
// vectors s_i, i.e. iff all s_i lie in an open half-plane. We find the two
// extreme control vectors of that cone exactly: s^- (the most clockwise) and
// s^+ (the most counter-clockwise). They are the "steepest" vectors relative
// to any axis d inside the cone; Sec. 3.2 advises the bisector direction
// (see curve_axis() for its 1-norm form, Sec. 3.7).
#pragma once

#include <iterator>
#include <optional>
#include <utility>

#include "backends/backend_concept.hpp"
#include "core/bezier.hpp"

namespace bguard {

template <Backend B>
struct CurveAxis {
  using V = Vec2<typename B::FT>;
  V s_minus;   ///< clockwise-most control vector
  V s_plus;    ///< counter-clockwise-most control vector
  V d;         ///< axis, unit in the 1-norm, d.s_i > 0 for all control vectors
  V n;         ///< unit normal counter-clockwise of d, inside the cone of s^+ and -s^-
};

/// The extreme vectors (cw-most a, ccw-most b) of vectors v[0..m), m >= 1,
/// or nullopt unless they all lie in an open half-plane (no zero vector, no
/// two opposite ones). Exact: decided with B's predicates only.
template <Backend B, class It>
std::optional<std::pair<Vec2<typename B::FT>, Vec2<typename B::FT>>> vector_cone(It first, It last) {
  return vector_cone<B>(first, last, last, last);
}

/// The same for the vectors of [first, last) followed by those of
/// [first2, last2) (one sequence, without copying it).
template <Backend B, class It, class It2>
std::optional<std::pair<Vec2<typename B::FT>, Vec2<typename B::FT>>> vector_cone(It first, It last, It2 first2,
                                                                                  It2 last2) {
  using V = Vec2<typename B::FT>;
  const V zero{};
  if (first == last) {
    if (first2 == last2) return std::nullopt;
    return vector_cone<B>(first2, last2);
  }
  if (*first == zero) return std::nullopt;
  const V* a = &*first;  // current cone [a, b], counter-clockwise from a to b, angle < pi
  const V* b = a;
  auto step = [&](const V& v) {
    if (v == zero) return false;
    const int ca = B::sign_cross(*a, v), cb = B::sign_cross(v, *b);
    if ((ca == 0 && B::sign_dot(*a, v) < 0) || (cb == 0 && B::sign_dot(v, *b) < 0)) return false;  // opposite
    if (ca >= 0 && cb >= 0) return true;  // inside the cone
    if (ca < 0) {                         // clockwise of a: widen to [v, b]
      if (cb <= 0) return false;
      a = &v;
    } else {                              // counter-clockwise of b: widen to [a, v]
      if (ca <= 0) return false;
      b = &v;
    }
    return true;
  };
  for (It it = std::next(first); it != last; ++it)
    if (!step(*it)) return std::nullopt;
  for (It2 it = first2; it != last2; ++it)
    if (!step(*it)) return std::nullopt;
  return std::make_pair(*a, *b);
}

/// The axis and normal for a cone of vectors with extreme vectors s^- (cw-most)
/// and s^+ (ccw-most): d.s > 0 for every vector s of the cone and n (the ccw
/// perpendicular of d, unit in B's norm) with n.s^+ > 0 > n.s^-.
template <Backend B>
CurveAxis<B> axis_from_cone(const Vec2<typename B::FT>& s_minus, const Vec2<typename B::FT>& s_plus) {
  using FT = typename B::FT;
  CurveAxis<B> ax;
  ax.s_minus = s_minus;
  ax.s_plus = s_plus;
  // The normal n must lie (i) inside the cone V spanned by s^+ and -s^-
  // (Sec. 3.3.1: "Note that V_i contains n"), and (ii) have n.s^+ > 0 and
  // n.s^- < 0, so that the guard x + delta n lies above the whole control
  // polygon in direction n (Sec. 3.3.1 needs a line L separating them).
  // With the 2-norm bisector of s^+ and s^- both always hold. With the
  // 1-norm of Sec. 3.7 the paper's d = s^+/|s^+| + s^-/|s^-| keeps (ii) but
  // can violate (i) when the cone angle alpha exceeds 90 degrees, and the
  // 1-norm bisector of V keeps (i) but can violate (ii) when alpha is below 90
  // degrees (both found by randomised testing). The set satisfying (ii) is
  // the cone from perp(s^-) to perp(s^+) of angle alpha; it contains V when
  // alpha > 90 and lies inside V otherwise. So: alpha <= 90 (s^+.s^- >= 0):
  // the paper's d and n = perp(d); alpha > 90: n = the 1-norm bisector of V
  // and d its clockwise perpendicular. Either d satisfies d.s_i > 0 for all i
  // (Def. 3.4), and in the 2-norm both are the paper's bisector.
  if (B::sign_dot(ax.s_plus, ax.s_minus) >= 0) {
    ax.d = ax.s_plus / B::norm(ax.s_plus) + ax.s_minus / B::norm(ax.s_minus);
    ax.n = perp(ax.d) / B::norm(ax.d);
  } else {
    const Vec2<FT> m = ax.s_plus / B::norm(ax.s_plus) - ax.s_minus / B::norm(ax.s_minus);
    ax.n = m / B::norm(m);
    ax.d = Vec2<FT>(ax.n.y, FT(-ax.n.x));
  }
  return ax;
}

/// The curve axis of a control polygon (size n+1 >= 2), or nullopt if the
/// curve is not guardable.
template <Backend B>
std::optional<CurveAxis<B>> curve_axis(const Poly<typename B::FT>& c) {
  const Poly<typename B::FT> s = control_vectors(c);
  const auto cone = vector_cone<B>(s.begin(), s.end());
  if (!cone) return std::nullopt;
  return axis_from_cone<B>(cone->first, cone->second);
}

}  // namespace bguard
