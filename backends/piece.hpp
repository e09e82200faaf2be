// A curve piece: a sub-curve of one input curve, with its guards and envelope
// (the unit the steps (1)-(4) of BG Sec. 3.4 work on).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <optional>
#include <vector>

#include "backends/envelope_intersection.hpp"
#include "backends/exact_backend.hpp"
#include "backends/guard.hpp"
#include "backends/short_choices.hpp"
#include "core/rational_bezier.hpp"

namespace bguard {

/// Axis-aligned box in doubles that encloses a polygon with exact coordinates
/// (rounded outward), for the spatial search of step (2).
struct Box2 {
  double xmin, ymin, xmax, ymax;
};

/// An element placement of one side (rbg constructions, RBG Sec. 3.3 and
/// App. A): the tip, the second row q_0 .. q_{n-1}, the rows' direction
/// when it is not the axis d, and what the net needs of the side frame
/// (the axis d and the point o). make_guarded() keeps it in the piece
/// together with the context it was made in, and element() reuses it in
/// step (4) instead of rebuilding the same numbers.
template <class FT>
struct SidePlacement {
  Vec2<FT> tip;
  std::vector<Vec2<FT>> q;
  std::optional<Vec2<FT>> rows;  ///< the rows' direction when not the axis d (App. A's chord frame)
  bool sec33 = false;            ///< Sec. 3.3's placement: q evenly spaced on L, q_0 on p_0 tip, q_{n-1} on p_n tip
  bool q_complete = true;        ///< false: only q_0 and q_{n-1} set (an exact Sec. 3.3 placement kept for its tip)
  Vec2<FT> d{}, o{};             ///< the side frame's axis d and point o
  std::optional<FT> height{};    ///< n.(tip - p_0) when the placement computed it
  FT mu{};                       ///< the context it was made in
  int o_point = -1;
  /// The element net when the placement built it to be checked (App. A:
  /// RbgConstruction::place()); step (4) then uses it instead of building it again.
  std::vector<Vec2<FT>> net{};
};

template <Backend B>
struct Piece {
  using FT = typename B::FT;
  std::size_t curve = 0;     ///< position of the input curve in the file
  int depth = 0;             ///< number of bisections from the input curve
  Rational s0 = 0, s1 = 1;   ///< parameter interval in the input curve's own parameter
  Poly<FT> c;                ///< control points, degree n (the mesh degree)
  std::vector<FT> w;         ///< weights of c, empty for a polynomial piece (RBG Def. 2)
  typename B::CurveCompanion companion{};  ///< what B keeps to construct the halves (backend_concept.hpp)
  /// Rational pieces: the exact homogeneous restriction of the input curve
  /// (degree n - 1), in integers up to a positive factor; c and w are its
  /// unit-end-weight form (core/rational_bezier.hpp), in B's numbers.
  /// Bisection works on this exact form (RBG eqs. 2-3) without divisions.
  std::optional<IntegralHomogeneousCurve> hom;
  bool guard_left = true, guard_right = true;  ///< sides that get a guarding triangle
  FT w_hat{};                ///< the curve's initial width (Sec. 3.2), fixed during step (2)
  // Filled by the construction's make_guarded():
  std::array<Vec2<FT>, 2> tip{};  ///< the element tips (BG guards o_l, o_r), left and right
  Vec2<FT> normal{};         ///< the left side's normal n (resolution test of step 2)
  SideGuard<B> left, right;  ///< bg only: left guard o_l; right guard o_r = construction on the reversed curve
  FT height{};               ///< envelope height |n.(o_l - o_r)|
  Envelope<FT> envelope{};   ///< [p_0, o_r, p_n, o_l], one-sided: the unguarded corner is x of that side
  EnvelopeIntervals envelope_iv{};  ///< the envelope in enclosing double intervals (filter)
  Box2 box{};
  /// rbg only: each side's placement as make_guarded() made it (construction_rbg.hpp).
  std::array<std::optional<SidePlacement<FT>>, 2> placement{};

  // Moves declared noexcept (see core/vec2.hpp) so that growing a vector of
  // pieces moves them instead of copying every exact number.
  Piece() = default;
  Piece(const Piece&) = default;
  Piece(Piece&&) noexcept = default;
  Piece& operator=(const Piece&) = default;
  Piece& operator=(Piece&&) noexcept = default;
};

/// Fills the envelope's interval copy and the box from p.envelope; false if
/// a vertex is not finite (float rounding).
template <Backend B>
bool finish_envelope(Piece<B>& p) {
  double b[4] = {1e308, 1e308, -1e308, -1e308};
  p.envelope_iv.v.resize(p.envelope.size());
  for (std::size_t k = 0; k < p.envelope.size(); ++k) {
    const auto& v = p.envelope[k];
    if (!B::is_finite(v.x) || !B::is_finite(v.y)) return false;
    const auto ix = B::to_interval(v.x), iy = B::to_interval(v.y);
    p.envelope_iv.v[k] = {ix.first, ix.second, iy.first, iy.second};
    b[0] = std::min(b[0], ix.first);
    b[1] = std::min(b[1], iy.first);
    b[2] = std::max(b[2], ix.second);
    b[3] = std::max(b[3], iy.second);
  }
  p.box = {b[0], b[1], b[2], b[3]};
  return true;
}

/// The element representation of a rational piece: its exact
/// unit-end-weight form `f` (of p.hom) in B's numbers.
template <Backend B>
void set_rational_form(Piece<B>& p, const RationalPoly<Rational>& f) {
  p.c.clear();
  p.w.clear();
  for (const auto& v : f.p) p.c.push_back({B::from_rational(v.x), B::from_rational(v.y)});
  for (const auto& x : f.w) p.w.push_back(B::from_rational(x));
}
/// The same, computing the form from p.hom: reduced fractions for exact
/// numbers; for doubles the nearest double of each unreduced fraction (the
/// same doubles, without a gcd).
template <Backend B>
void set_rational_form(Piece<B>& p) {
  if constexpr (std::is_same_v<typename B::FT, double>) {
    const UnitEndWeightFractions f = unit_end_weight_fractions(*p.hom);
    p.c.clear();
    p.w.clear();
    for (std::size_t k = 0; k < f.pw.size(); ++k) {
      p.c.push_back({nearest_double(f.px[k], f.pw[k]), nearest_double(f.py[k], f.pw[k])});
      p.w.push_back(k == 0 || k + 1 == f.pw.size() ? 1.0 : nearest_double(f.pw[k], f.scale));
    }
  } else {
    set_rational_form(p, unit_end_weight_form(*p.hom));
  }
}

namespace detail {

/// Float: the exact-predicate check of a bg envelope [p_0, o_r, p_n, o_l]
/// (Def. 3.5) as rounded, before it is used: convex, enclosing the control
/// polygon (hence the curve, and with its corners both guarding triangles),
/// p_0 and p_n strict vertices, each guard strictly on its side of the chord.
/// Exact constructions satisfy it by construction (Sec. 3.2). Returns a
/// bitmask of the corners whose edges fail (1: o_r / x_r, 2: o_l / x_l) and
/// what failed first in `why`.
template <Backend B>
int bg_envelope_failures(const Piece<B>& p, std::string& why) {
  const auto& E = p.envelope;
  int bad = 0;
  for (std::size_t e = 0; e < 4; ++e) {
    const auto& a = E[e];
    const auto& b = E[(e + 1) % 4];
    const int corner = e < 2 ? 1 : 2;  // edges 0, 1 end or start at o_r; 2, 3 at o_l
    if (a == b) continue;
    for (std::size_t i = 1; i + 1 < p.c.size(); ++i)
      if (B::orientation(a, b, p.c[i]) < 0) {
        if (!bad) why = "control point " + std::to_string(i) + " lies outside envelope edge " + std::to_string(e);
        bad |= corner;
        break;
      }
    for (std::size_t k = 0; k < 4; ++k)
      if (B::orientation(a, b, E[k]) < 0) {
        if (!bad) why = "the envelope is not convex at its edge " + std::to_string(e);
        bad |= corner;
        break;
      }
  }
  if (B::orientation(E[3], E[0], E[1]) <= 0 || B::orientation(E[1], E[2], E[3]) <= 0) {
    if (!bad) why = "an end point of the curve is not a strict envelope vertex";
    bad |= 3;
  }
  if (p.guard_left && B::orientation(p.c.front(), p.c.back(), p.left.o) <= 0) {
    if (!bad) why = "the left guard is not strictly left of the chord";
    bad |= 2;
  }
  if (p.guard_right && B::orientation(p.c.back(), p.c.front(), p.right.o) <= 0) {
    if (!bad) why = "the right guard is not strictly right of the chord";
    bad |= 1;
  }
  return bad;
}

/// The envelope, tips, normal and height from the two side guards.
template <Backend B>
void set_envelope(Piece<B>& p) {
  using FT = typename B::FT;
  p.height = envelope_height<B>(p.left, p.right);
  // One-sided envelope (closed mode, Sec. 3.4 Remark "closed domain"): the
  // unguarded side keeps the parallelogram corner x, which still encloses
  // the control polygon and hence the curve.
  const Vec2<FT>& ol = p.guard_left ? p.left.o : p.left.x;
  const Vec2<FT>& orr = p.guard_right ? p.right.o : p.right.x;
  p.envelope = {p.c.front(), orr, p.c.back(), ol};
  p.tip = {p.left.o, p.right.o};
  p.normal = p.left.axis.n;
}

/// Exact backend: a short guard o for one side (issue 10), or false.
///
/// Which point: the paper's o = x + mu (w^2/w_hat) n, lowered by 1/128 of
/// its offset (to o* = x + (127/128) mu (w^2/w_hat) n) and rounded to a
/// dyadic grid (short_choices.hpp) finer than half of o*'s distance to the
/// sides of the open wedge W = {x + a s^+ - b s^-: a, b > 0} above x and to
/// the paper's straight sides p_0 o and p_n o (distances in doubles). So
/// the guarding triangle lies inside the paper's (the envelope shrinks by
/// at most ~1/128 of its height and never grows, so step (2) sees no
/// conflict the paper's envelopes would not have, and heights stay O(w^2),
/// Lemma 3.7). Which piece step (2) bisects still depends on the heights,
/// so the bisection counts can differ either way (on 8 + 8 poly100 C/D
/// instances the element totals were equal; per instance within 1 %).
///
/// Why it is valid: it is kept only if it lies strictly inside W (decided
/// exactly), and any o in W serves Sec. 3.2-3.3.1 as the paper's point does
/// (the paper: "correct for any positive mu"): the control polygon lies in
/// the triangle (p_0, x, p_n), so the guarding triangle (p_0, p_n, o)
/// encloses the curve; n.o > n.x exceeds every control point's level;
/// o - p_0 and o - p_n lie strictly inside the cone spanned by s^+ and -s^-
/// (the columns' 1-vectors, Prop. 3.9); and r (on p_n o, Sec. 3.3.1) is
/// strictly below o: with p_{n-1} = p_n - l s^+ - k s^- inside the triangle,
/// k <= b where x = p_n - b s^-, while o - p_n has -s^- coefficient
/// b + (o's b) > k. (Envelope convexity is checked by the caller.)
///
/// `x_exact`: whether g.x holds the exact x. If not, x is taken in doubles
/// (the target only; exact x is an intersection of two lines through long
/// points, and the wedge test does not need it: x lies on p_0 + a s^+ and
/// on p_n + b s^-, so (o - x) x s^+ = (o - p_0) x s^+ and (o - x) x s^- =
/// (o - p_n) x s^-), and computed exactly (into g.x) only where needed: an
/// ill-conditioned intersection, or short input (below).
/// The exact guard base x into g, computed once (`known`: whether g.x holds it).
inline void ensure_guard_base(SideGuard<ExactBackend>& g, const Poly<ExactBackend::FT>& c, bool& known) {
  if (!known) g.x = guard_base<ExactBackend>(c, g.axis);
  known = true;
}

inline bool short_guard(SideGuard<ExactBackend>& g, const Poly<ExactBackend::FT>& c, const ExactBackend::FT& mu,
                        const ExactBackend::FT& w_hat, bool& x_exact) {
  using Q = ExactBackend::FT;
  using namespace short_choice;
  const double p0x = to_double(c.front().x), p0y = to_double(c.front().y), pnx = to_double(c.back().x),
               pny = to_double(c.back().y);
  const double w = std::abs(p0x - pnx) + std::abs(p0y - pny);
  const double h = to_double(mu) * (w * w / to_double(w_hat));
  const double spx = to_double(g.axis.s_plus.x), spy = to_double(g.axis.s_plus.y),
               smx = to_double(g.axis.s_minus.x), smy = to_double(g.axis.s_minus.y);
  auto exact_x = [&] { ensure_guard_base(g, c, x_exact); };
  double xx = 0, xy = 0;
  if (!x_exact) {
    const double den = spx * smy - spy * smx;
    if (std::abs(den) > 0x1p-20 * (std::abs(spx) + std::abs(spy)) * (std::abs(smx) + std::abs(smy)) &&
        std::isfinite(den)) {
      const double a = ((pnx - p0x) * smy - (pny - p0y) * smx) / den;
      xx = p0x + a * spx, xy = p0y + a * spy;
    } else {
      exact_x();  // nearly parallel sides: the doubles would misplace x
    }
  }
  if (x_exact) xx = to_double(g.x.x), xy = to_double(g.x.y);
  const double nx = to_double(g.axis.n.x), ny = to_double(g.axis.n.y);
  const double ox = xx + h * nx, oy = xy + h * ny;                                  // the paper's o
  const double sx = xx + (127.0 / 128) * h * nx, sy = xy + (127.0 / 128) * h * ny;   // o*
  auto dist = [&](double ax, double ay, double ux, double uy) { return distance_to_line(sx, sy, ax, ay, ux, uy); };
  const double r = std::min({dist(xx, xy, to_double(g.axis.s_plus.x), to_double(g.axis.s_plus.y)),
                             dist(xx, xy, to_double(g.axis.s_minus.x), to_double(g.axis.s_minus.y)),
                             dist(p0x, p0y, ox - p0x, oy - p0y), dist(pnx, pny, ox - pnx, oy - pny)});
  const auto k = grid_for(r / 2);
  if (!k || !std::isfinite(sx) || !std::isfinite(sy)) return false;
  auto grid = grid_point_inline(sx, sy, *k);
  if (!grid) return false;
  Vec2<Q> o = std::move(*grid);
  // Strictly in W: cross(s^+, o - x) > 0 and cross(s^-, o - x) > 0 (see above).
  if (ExactBackend::sign_cross_diff(o, c.front(), g.axis.s_plus) >= 0 ||
      ExactBackend::sign_cross_diff(o, c.back(), g.axis.s_minus) >= 0)
    return false;
  // Short input (integers, small fractions) can make the formula's point
  // shorter than the grid's: then it is kept. (Double input makes x an
  // intersection of ~110-bit numbers, never shorter than a grid point.)
  const std::size_t input_bits =
      std::max({bits(c.front()), bits(c.back()), bits(g.axis.s_plus), bits(g.axis.s_minus)});
  if (input_bits <= 32) exact_x();
  if (x_exact && bits(g.x) < bits(o)) {
    Vec2<Q> f = paper_guard_point<ExactBackend>(g, c, mu, w_hat);
    if (bits(f) <= bits(o)) o = std::move(f);
  }
  g.o = std::move(o);
  return true;
}

}  // namespace detail

/// Computes guards, envelope and box of a guardable piece. Precondition:
/// curve_axis(p.c) exists and p.w_hat > 0. Returns false if the float
/// backend produced a non-finite or degenerate construction (with what was
/// measured in `why`, when given).
///
/// Float (float_fallback.hpp): the rounded envelope is checked with exact
/// predicates (detail::bg_envelope_failures). When it fails, both guards
/// are constructed exactly from the piece's doubles and rounded to nearest;
/// when that fails too (a corner on an envelope edge in exact numbers, such
/// as the unguarded corner x of a piece whose first control vector is s^-,
/// is off that edge by half an ulp after rounding), the failing corner is
/// moved outward along its side's normal by 2^k ulps, k = 0, 1, ..., until
/// the check holds (the envelope only grows). Each is counted as a guard
/// fallback.
template <Backend B>
bool make_guarded(Piece<B>& p, const typename B::FT& mu, std::string* why = nullptr, bool short_choices = true) {
  using FT = typename B::FT;
  constexpr bool exact = is_exact_number_v<FT>;
  // Exact backend: a short axis (curve_axis.hpp short_axis(), issue 10).
  // The guards' wedges do not depend on it (x is fixed by s^+ and s^-), so
  // the short guards below and the element net (Sec. 3.3.1) use it as they
  // would the paper's bisector.
  const auto ax = curve_axis<B>(p.c, exact && short_choices);
  if (!ax) {
    if (why) *why = "the piece is not guardable (Def. 3.1)";
    return false;
  }
  // The reversed curve's control vectors are the negated ones in reverse
  // order; a half-turn keeps their angular order, so its extreme vectors are
  // -s^- (clockwise-most) and -s^+, and its axis and normal are -d and -n
  // (curve_axis() commutes with negation).
  const Poly<FT> rc = reversed(p.c);
  CurveAxis<B> rax;
  rax.s_minus = -ax->s_minus;
  rax.s_plus = -ax->s_plus;
  rax.d = -ax->d;
  rax.n = -ax->n;
  const bool lazy = exact && short_choices;  // x exactly only where needed (short_guard())
  p.left = left_guard<B>(p.c, *ax, mu, p.w_hat, !lazy, !lazy);
  p.right = left_guard<B>(rc, rax, mu, p.w_hat, !lazy, !lazy);
  if constexpr (exact) if (short_choices) {
    // Short guards (issue 10), kept only if the envelope's Def. 3.5
    // properties hold for them exactly; else the formula's guards.
    bool x_left = false, x_right = false;
    auto exact_x = [&](int side) {
      if (side == 0) detail::ensure_guard_base(p.left, p.c, x_left);
      else detail::ensure_guard_base(p.right, rc, x_right);
    };
    const bool short_left = detail::short_guard(p.left, p.c, mu, p.w_hat, x_left);
    const bool short_right = detail::short_guard(p.right, rc, mu, p.w_hat, x_right);
    // The one-sided envelope keeps x as its corner (set_envelope()).
    if (!p.guard_left || !short_left) exact_x(0);
    if (!p.guard_right || !short_right) exact_x(1);
    if (!short_left) p.left.o = paper_guard_point<B>(p.left, p.c, mu, p.w_hat);
    if (!short_right) p.right.o = paper_guard_point<B>(p.right, rc, mu, p.w_hat);
    bool ok = true;
    if (short_left || short_right) {
      // The wedges give every other property of Def. 3.5 (each guarding
      // triangle encloses the control polygon, each guard strictly on its
      // side); convexity at p_0 and p_n is checked (two guards deep in
      // their wedges could make a reflex corner there; four left turns make
      // a quadrilateral convex).
      detail::set_envelope(p);
      const auto& E = p.envelope;
      ok = B::orientation(E[3], E[0], E[1]) > 0 && B::orientation(E[1], E[2], E[3]) > 0;
    }
    if (!ok) {
      if (short_left) exact_x(0), p.left.o = paper_guard_point<B>(p.left, p.c, mu, p.w_hat);
      if (short_right) exact_x(1), p.right.o = paper_guard_point<B>(p.right, rc, mu, p.w_hat);
    }
  }
  detail::set_envelope(p);
  if constexpr (std::is_same_v<FT, double>) {
    std::string failed;
    int bad = 0;
    auto finite = [&] {
      for (const auto& v : p.envelope)
        if (!B::is_finite(v.x) || !B::is_finite(v.y)) return false;
      return B::is_finite(p.height);
    };
    if (!finite() || (bad = detail::bg_envelope_failures(p, failed)) != 0) {
      ++fallback_stats().guards;
      // The same guards from the same doubles in exact numbers (Sec. 3.2), rounded to nearest.
      using E = ExactBackend;
      const Poly<E::FT> ce = convert_poly<E::FT>(p.c);
      const auto eax = curve_axis<E>(ce);
      if (!eax) {
        if (why) *why = "the piece is not guardable in exact numbers";
        return false;
      }
      CurveAxis<E> erax;
      erax.s_minus = -eax->s_minus;
      erax.s_plus = -eax->s_plus;
      erax.d = -eax->d;
      erax.n = -eax->n;
      const E::FT emu(mu), ew(p.w_hat);
      const SideGuard<E> el = left_guard<E>(ce, *eax, emu, ew), er = left_guard<E>(reversed(ce), erax, emu, ew);
      p.left.x = convert<double>(el.x);
      p.left.o = convert<double>(el.o);
      p.right.x = convert<double>(er.x);
      p.right.o = convert<double>(er.o);
      detail::set_envelope(p);
      failed.clear();
      bad = finite() ? detail::bg_envelope_failures(p, failed) : 3;
      for (int k = 0; bad != 0 && k < 64; ++k) {
        for (int side = 0; side < 2; ++side) {
          if (!(bad & (side == 0 ? 2 : 1))) continue;
          SideGuard<B>& g = side == 0 ? p.left : p.right;
          Vec2<FT>& corner = (side == 0 ? p.guard_left : p.guard_right) ? g.o : g.x;
          const double ulp = std::max(std::fabs(corner.x), std::fabs(corner.y)) * 0x1p-52 + 0x1p-1074;
          corner = corner + std::ldexp(ulp, k) * g.axis.n;
        }
        detail::set_envelope(p);
        failed.clear();
        bad = finite() ? detail::bg_envelope_failures(p, failed) : 3;
      }
      if (bad != 0) {
        if (why)
          *why = "the guards constructed exactly from the piece's doubles and rounded (then moved outward by up to "
                 "2^63 ulps) still fail the envelope check: " +
                 failed;
        return false;
      }
    }
  }
  if (!finish_envelope(p)) {
    if (why) *why = "an envelope vertex is not finite";
    return false;
  }
  return B::is_finite(p.height);
}

/// Bisects a piece at t = 1/2 (Sec. 3.2): two children with the parent's
/// sides and w_hat, parameter intervals halved exactly, control points by the
/// backend's sub-curve construction (exact, or the nearest doubles); rational
/// pieces by exact rational de Casteljau (RBG eqs. 2-3) on the homogeneous
/// form, then its unit-end-weight form.
template <Backend B>
std::pair<Piece<B>, Piece<B>> bisect_piece(const Piece<B>& p) {
  Piece<B> a, b;
  if (p.hom) {
    auto [hl, hr] = bisect(*p.hom);
    a.hom = std::move(hl);
    b.hom = std::move(hr);
    set_rational_form(a);
    set_rational_form(b);
  } else {
    auto [l, r] = B::bisect_curve(p.c, p.companion, a.companion, b.companion);
    a.c = std::move(l);
    b.c = std::move(r);
  }
  a.curve = b.curve = p.curve;
  a.depth = b.depth = p.depth + 1;
  const Rational mid = (p.s0 + p.s1) / 2;
  a.s0 = p.s0; a.s1 = mid;
  b.s0 = mid;  b.s1 = p.s1;
  a.guard_left = b.guard_left = p.guard_left;
  a.guard_right = b.guard_right = p.guard_right;
  a.w_hat = b.w_hat = p.w_hat;
  return {std::move(a), std::move(b)};
}

}  // namespace bguard
