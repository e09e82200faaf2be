// Short rationals for the exact backend's free choices (issue 10).
//
// Several points of the construction are free inside an open region: BG's
// guard o (Sec. 3.2: "the construction is correct for any positive mu", i.e.
// any o strictly inside the wedge above x, see below), the split point of a
// triangle touching two guarding triangles (Sec. 3.4 (3): any point strictly
// inside it), the bounding rectangle of a bbox domain (any rectangle
// strictly around every envelope), RBG's tip (Sec. 3.3: any point strictly
// inside the common region R, above both endpoints, in Lemma 7's slab).
// The paper's formulas land on long rationals (an intersection of two lines
// through long points, divided by 1-norms); every later construction that
// uses them (nets, straight elements, the written mesh, the verifier) pays
// for their length. Here each such point is replaced by a short dyadic
// point within a small distance of the formula's point, and kept only if
// the region's conditions hold for it exactly (otherwise the formula's
// point is kept). The distance is a fraction of the point's distance to the
// region's boundary, so the construction's scale (Lemma 3.7 / RBG Lemma 7:
// heights O(w^2)) is unchanged.
//
// Points on the curves (control points, restrictions of sub-curves) are not
// free and are never touched here.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <gmpxx.h>

#include "core/inline_rational.hpp"
#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard::short_choice {

/// The multiple of 2^-k nearest to q (ties upward): one division.
inline Rational round_dyadic(const Rational& q, int k) {
  mpz_class num = q.get_num();
  if (k >= 0) num <<= static_cast<mp_bitcnt_t>(k);
  mpz_class den = q.get_den();
  if (k < 0) den <<= static_cast<mp_bitcnt_t>(-k);
  // floor((2 num + den) / (2 den)) is the nearest integer to num / den.
  mpz_class r;
  mpz_class twice_num = num * 2 + den;
  mpz_class twice_den = den * 2;
  mpz_fdiv_q(r.get_mpz_t(), twice_num.get_mpz_t(), twice_den.get_mpz_t());
  Rational out(r);
  if (k > 0) mpq_div_2exp(out.get_mpq_t(), out.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
  else if (k < 0) mpq_mul_2exp(out.get_mpq_t(), out.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
  return out;
}

/// The grid exponent k for a point that may move by at most `radius` (> 0,
/// a double estimate): spacing 2^-k <= radius, so rounding each coordinate
/// to the nearest multiple moves the point by less than 0.71 * radius.
/// nullopt when the radius is not a positive finite double.
inline std::optional<int> grid_for(double radius) {
  if (!(radius > 0) || !std::isfinite(radius)) return std::nullopt;
  int e = 0;
  std::frexp(radius, &e);  // radius in [2^(e-1), 2^e)
  return 1 - e;            // 2^-(1-e) = 2^(e-1) <= radius
}

/// v rounded to the nearest multiple of 2^-k: exact in doubles (rounding a
/// double to a coarser dyadic grid); not finite when 2^k v overflows.
inline double round_to_grid(double v, int k) { return std::ldexp(std::nearbyint(std::ldexp(v, k)), -k); }

/// The point (x, y) (doubles) rounded to the dyadic grid of spacing 2^-k,
/// exactly as rationals.
inline Vec2<Rational> grid_point(double x, double y, int k) {
  return {rational_from_double(round_to_grid(x, k)), rational_from_double(round_to_grid(y, k))};
}

/// The same in the exact backend's numbers, without GMP; nullopt when a
/// rounded coordinate is not finite.
inline std::optional<Vec2<InlineRational>> grid_point_inline(double x, double y, int k) {
  const double gx = round_to_grid(x, k), gy = round_to_grid(y, k);
  if (!std::isfinite(gx) || !std::isfinite(gy)) return std::nullopt;
  return Vec2<InlineRational>{InlineRational(gx), InlineRational(gy)};
}

/// p rounded to the dyadic grid of spacing 2^-k.
inline Vec2<Rational> round_dyadic(const Vec2<Rational>& p, int k) { return {round_dyadic(p.x, k), round_dyadic(p.y, k)}; }
inline Vec2<InlineRational> round_dyadic(const Vec2<InlineRational>& p, int k) {
  return {InlineRational(round_dyadic(p.x.rational(), k)), InlineRational(round_dyadic(p.y.rational(), k))};
}

/// Distance (Euclidean, in doubles: an estimate for choosing a grid, never
/// a decision) from (px, py) to the line through (ax, ay) with direction
/// (ux, uy); 0 for a zero direction.
inline double distance_to_line(double px, double py, double ax, double ay, double ux, double uy) {
  const double len = std::hypot(ux, uy);
  if (!(len > 0)) return 0;
  return std::abs(ux * (py - ay) - uy * (px - ax)) / len;
}

/// Bits of the longest numerator or denominator of p (for choosing whether
/// shortening is worth it).
inline std::size_t bits(const Vec2<Rational>& p) {
  auto b = [](const Rational& q) {
    return std::max(mpz_sizeinbase(q.get_num_mpz_t(), 2), mpz_sizeinbase(q.get_den_mpz_t(), 2));
  };
  return std::max(b(p.x), b(p.y));
}
inline std::size_t bits(const Vec2<InlineRational>& p) { return std::max(p.x.bits(), p.y.bits()); }

}  // namespace bguard::short_choice
