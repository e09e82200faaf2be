// Guardability (BG Def. 3.1) and the curve axis (Def. 3.4).
//
// A curve is guardable iff some direction d has d.s_i > 0 for all control
// vectors s_i, i.e. iff all s_i lie in an open half-plane. We find the two
// extreme control vectors of that cone exactly: s^- (the most clockwise) and
// s^+ (the most counter-clockwise). They are the "steepest" vectors relative
// to any axis d inside the cone; Sec. 3.2 advises the bisector direction
// (see curve_axis() for its 1-norm form, Sec. 3.7).
#pragma once

#include <cmath>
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
  V d;         ///< axis, d.s_i > 0 for all control vectors; unit in the 1-norm (paper), short (short_axis)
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

/// Exact backend (issue 10): an axis with short coordinates, or nullopt.
///
/// Def. 3.4 asks only d.s_i > 0 for every control vector; Sec. 3.2 advises
/// the bisector, and axis_from_cone()'s comment derives what the guard and
/// the element net need of n = perp(d): (ii) n.s^+ > 0 > n.s^- and (i) n
/// inside the cone spanned by s^+ and -s^-. With alpha the angle from s^- to
/// s^+, all three hold exactly for the directions d strictly inside the cone
/// F from e_1 to e_2: (s^-, s^+) when alpha <= 90 degrees, (perp_cw(s^+),
/// perp(s^-)) when alpha > 90; axis_from_cone()'s d is the 1-norm bisector
/// of F (d ~ e_1/|e_1| + e_2/|e_2|). The paper's bisector divides by two
/// 1-norms, and n divides again, so every level n.p and every line of the
/// net carries those long fractions (the exact step (4) ran in GMP because
/// of them). Here d is the direction with the simplest slope inside the
/// middle half of F (between 3 e_1 + e_2 and e_1 + 3 e_2, 1-norm unit e's):
/// a short vector (1, m) in a frame turned by a multiple of 90 degrees, and
/// n = perp(d) / |d|_1 (unit in the 1-norm, as the guard's offset mu w^2 /
/// w_hat n of Sec. 3.2 expects). d itself is not normalised: every use of it
/// (rows parallel to d, ordering along d) is invariant under scaling.
/// Staying in the middle half keeps the element shapes of the paper's
/// choice (d within a quarter of F's angle from the bisector).
///
/// The window is found in doubles (it only aims the choice); the three
/// conditions on the chosen d are then decided exactly, and nullopt (keep
/// the paper's axis) if any fails or the doubles under- or overflow.
template <Backend B>
std::optional<CurveAxis<B>> short_axis(const Vec2<typename B::FT>& sm, const Vec2<typename B::FT>& sp) {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  struct D2 {
    double x, y;
  };
  const D2 m{to_double(sm.x), to_double(sm.y)}, p{to_double(sp.x), to_double(sp.y)};
  D2 e1 = m, e2 = p;
  if (B::sign_dot(sp, sm) < 0) {
    e1 = {p.y, -p.x};  // perp_cw(s^+)
    e2 = {-m.y, m.x};  // perp(s^-)
  }
  const double l1 = std::abs(e1.x) + std::abs(e1.y), l2 = std::abs(e2.x) + std::abs(e2.y);
  if (!(l1 > 0) || !(l2 > 0) || !std::isfinite(l1) || !std::isfinite(l2)) return std::nullopt;
  e1 = {e1.x / l1, e1.y / l1};
  e2 = {e2.x / l2, e2.y / l2};
  D2 u1{3 * e1.x + e2.x, 3 * e1.y + e2.y}, u2{e1.x + 3 * e2.x, e1.y + 3 * e2.y};  // counter-clockwise u1 -> u2
  // Turn by quarter turns, (x, y) -> (-y, x), until the window's middle lies
  // in the first quadrant.
  int turns = 0;
  for (D2 c{u1.x + u2.x, u1.y + u2.y}; !(c.x > 0 && c.y >= 0); c = {-c.y, c.x}) {
    u1 = {-u1.y, u1.x};
    u2 = {-u2.y, u2.x};
    if (++turns == 4) return std::nullopt;  // a zero middle
  }
  V d;
  if (u1.y <= 0 && u2.y >= 0) {
    d = V(FT(1), FT(0));  // the window holds the turned x axis: the simplest direction of all
  } else if (u1.x > 0 && u1.y > 0) {
    // Both in the first quadrant (u2 possibly on or past the y axis): slopes m1 < m2.
    const double m1 = u1.y / u1.x, m2 = u2.x > 0 ? u2.y / u2.x : m1 + 1;
    if (!(m1 < m2) || !std::isfinite(m2)) return std::nullopt;
    d = V(FT(1), B::between(FT(m1), FT(m2)));
  } else {
    return std::nullopt;
  }
  for (int k = 0; k < turns; ++k) d = V(d.y, FT(-d.x));  // turn back
  CurveAxis<B> ax;
  ax.s_minus = sm;
  ax.s_plus = sp;
  ax.n = perp(d) / B::norm(d);
  ax.d = std::move(d);
  // d.s > 0 on both extremes (then on every control vector, the cone being
  // narrower than pi), n.s^+ > 0 > n.s^-, n strictly inside cone(s^+, -s^-).
  if (B::sign_dot(ax.d, sp) <= 0 || B::sign_dot(ax.d, sm) <= 0) return std::nullopt;
  if (B::sign_dot(ax.n, sp) <= 0 || B::sign_dot(ax.n, sm) >= 0) return std::nullopt;
  if (B::sign_cross(sp, ax.n) <= 0 || B::sign_cross(ax.n, V(-sm)) <= 0) return std::nullopt;
  return ax;
}

/// The curve axis of a control polygon with the short axis (above) when
/// `short_choice` and it exists, else the paper's; nullopt if the curve is
/// not guardable.
template <Backend B>
std::optional<CurveAxis<B>> curve_axis(const Poly<typename B::FT>& c, bool short_choice) {
  const Poly<typename B::FT> s = control_vectors(c);
  const auto cone = vector_cone<B>(s.begin(), s.end());
  if (!cone) return std::nullopt;
  if (short_choice)
    if (auto ax = short_axis<B>(cone->first, cone->second)) return ax;
  return axis_from_cone<B>(cone->first, cone->second);
}

/// The curve axis of a control polygon (size n+1 >= 2), or nullopt if the
/// curve is not guardable.
template <Backend B>
std::optional<CurveAxis<B>> curve_axis(const Poly<typename B::FT>& c) {
  return curve_axis<B>(c, false);
}

}  // namespace bguard
