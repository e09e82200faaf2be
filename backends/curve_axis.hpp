// Guardability (BG Def. 3.1) and the curve axis (Def. 3.4).
//
// A curve is guardable iff some direction d has d.s_i > 0 for all control
// vectors s_i, i.e. iff all s_i lie in an open half-plane. We find the two
// extreme control vectors of that cone exactly: s^- (the most clockwise) and
// s^+ (the most counter-clockwise). They are the "steepest" vectors relative
// to any axis d inside the cone, and Sec. 3.2 advises the bisector
// d = s^+/|s^+| + s^-/|s^-| (here with the 1-norm, Sec. 3.7).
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
  V d;         ///< axis: s^+/|s^+| + s^-/|s^-|
  V n;         ///< normal: perp(d)/|d|, counter-clockwise of d
};

/// The extreme vectors (cw-most a, ccw-most b) of vectors v[0..m), m >= 1,
/// or nullopt unless they all lie in an open half-plane (no zero vector, no
/// two opposite ones). Exact: decided with B's predicates only.
template <Backend B, class It>
std::optional<std::pair<Vec2<typename B::FT>, Vec2<typename B::FT>>> vector_cone(It first, It last) {
  using V = Vec2<typename B::FT>;
  const V zero{};
  if (first == last || *first == zero) return std::nullopt;
  V a = *first, b = *first;  // current cone [a, b], counter-clockwise from a to b, angle < pi
  for (It it = std::next(first); it != last; ++it) {
    const V& v = *it;
    if (v == zero) return std::nullopt;
    const int ca = B::sign_cross(a, v), cb = B::sign_cross(v, b);
    if ((ca == 0 && B::sign_dot(a, v) < 0) || (cb == 0 && B::sign_dot(v, b) < 0)) return std::nullopt;  // opposite
    if (ca >= 0 && cb >= 0) continue;  // inside the cone
    if (ca < 0) {                      // clockwise of a: widen to [v, b]
      if (cb <= 0) return std::nullopt;
      a = v;
    } else {                           // counter-clockwise of b: widen to [a, v]
      if (ca <= 0) return std::nullopt;
      b = v;
    }
  }
  return std::make_pair(a, b);
}

/// The curve axis of a control polygon (size n+1 >= 2), or nullopt if the
/// curve is not guardable.
template <Backend B>
std::optional<CurveAxis<B>> curve_axis(const Poly<typename B::FT>& c) {
  const Poly<typename B::FT> s = control_vectors(c);
  const auto cone = vector_cone<B>(s.begin(), s.end());
  if (!cone) return std::nullopt;
  CurveAxis<B> ax;
  ax.s_minus = cone->first;
  ax.s_plus = cone->second;
  ax.d = ax.s_plus / B::norm(ax.s_plus) + ax.s_minus / B::norm(ax.s_minus);
  ax.n = perp(ax.d) / B::norm(ax.d);
  return ax;
}

}  // namespace bguard
