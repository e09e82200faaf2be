// Clean-up step 0 (bguard clean --rational approximate): rational curves
// replaced by chains of polynomial cubics with a proven distance bound.
//
// BG Sec. 5.3 meshed its clip art after it "approximated occasional rational
// curves by polynomial curves" (BG Sec. 1: a priori approximation, so the
// mesh conforms exactly to a prescribed polynomial curve); the polynomial
// constructions need polynomial input (core/curve_set.hpp). This step runs
// before the other five, so crossings, duplicates, zero-angle corners and
// the union that the approximation creates or changes are handled by them,
// and the final exact BG Sec. 3.1 check certifies the output.
//
// Why cubics: the lowest degree whose two inner control points are free to
// match both end points and both end derivatives of the arc (cubic Hermite
// interpolation). Matching the derivatives makes each piece leave its ends
// exactly in the arc's tangent directions, so the chain joins itself and the
// neighbouring curves without a kink or a zero-angle corner the input did
// not have, and the error falls as h^4 in the piece's parameter length h,
// so bisection needs few pieces. Clip art is cubic (BG Sec. 5.3), so an
// instance's largest degree stays 3.
//
// The bound. For the rational curve R = N / w (N(t) = sum w_i p_i B_i^n,
// w(t) = sum w_i B_i^n, all w_i > 0) and a polynomial P of degree m,
//   R(t) - P(t) = D(t) / w(t),   D = N - w P,
// a vector polynomial of degree n + m. Its Bernstein coefficients are exact
// (products of Bernstein polynomials:
//   D_k = sum_{i+j=k} C(n,i) C(m,j) / C(n+m,k) w_i (p_i - P_j)),
// |D(t)| <= max_k |D_k| (convex hull property: D(t) is a convex combination
// of the D_k) and w(t) >= min_i w_i > 0 (likewise), so
//   |R(t) - P(t)| <= max_k |D_k| / min_i w_i   for every t in [0, 1],
// decided as max_k |D_k|^2 <= (tol min_i w_i)^2 in exact rationals. It is
// a bound at equal parameters, so it bounds the Hausdorff distance between
// the curve as written and its chain (docs/formats.md "Arcs as rational
// quadratics").
#pragma once

#include <vector>

#include "clean/work.hpp"
#include "core/bezier.hpp"
#include "core/rational_bezier.hpp"

namespace bguard::clean {

/// The cubic Hermite interpolant of h (positive weights): P0 = R(0),
/// P3 = R(1), P1 = P0 + l0 (p1 - p0), P2 = P3 - l1 (p_n - p_{n-1}) with
/// l0 = n w1 / (3 w0), l1 = n w_{n-1} / (3 w_n) (p_i, w_i the Euclidean
/// control points and weights of h), so P'(0) = R'(0) = n (w1/w0)(p1 - p0)
/// and P'(1) = R'(1). Exact.
Poly<Rational> hermite_cubic(const HomogeneousCurve& h);

/// The proven squared bound B^2 of |R(t) - P(t)| over t in [0, 1] (header
/// comment): max_k |D_k|^2 / (min_i w_i)^2, exact. Precondition: positive weights.
Rational squared_approximation_bound(const HomogeneousCurve& h, const Poly<Rational>& p);

/// A chain of cubics approximating a curve over [0, 1].
struct CubicChain {
  bool ok = false;                     ///< every piece is within the tolerance
  std::vector<Rational> breaks;        ///< 0 = t_0 < ... < t_K = 1: piece k is the curve on [t_k, t_{k+1}]
  std::vector<Poly<Rational>> pieces;  ///< K cubics; piece k interpolates h at t_k and t_{k+1} exactly
  Rational bound_squared = 0;          ///< the largest proven squared bound of the pieces
  int depth = 0;                       ///< the deepest bisection used
};

/// Approximates h (positive weights) by cubic Hermite pieces: the whole
/// curve first, each piece whose proven bound exceeds tol bisected exactly
/// (homogeneous de Casteljau at 1/2, RBG eqs. 2-3) and retried, up to
/// `max_depth` levels; ok is false when a piece at that depth still misses tol.
/// Computed on the integral homogeneous form (no gcd while bisecting); every
/// piece is hermite_cubic() of the exact sub-curve, and its bound is
/// squared_approximation_bound() of it, exactly (the .cpp says why).
CubicChain approximate_by_cubics(const HomogeneousCurve& h, const Rational& tol, int max_depth = 30);

/// The step: every live rational curve (weights not all equal) is replaced
/// by its cubic chain within w.tolerance() (`rational_approximated`, with
/// the number of pieces in the reason and the proven bound as the
/// displacement), or rejected when the depth cap is reached
/// (`rational_approximation_rejected`, dropped). Curves whose control points
/// all coincide are left to step 1; a curve whose control points are
/// collinear and monotone along the chord is its chord exactly (the same
/// trace: `rational_approximated` as 1 line, displacement 0). Does nothing unless
/// w.opt.rational == RationalMode::approximate.
void approximate_rational_curves(Work& w);

}  // namespace bguard::clean
