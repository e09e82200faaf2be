// Rational Bézier curves in homogeneous form (RBG 2022 Def. 2, eqs. 2-3) and
// the exact unit-end-weight form that bguard's rational meshes use.
//
// Why not RBG Lemma 1: normalising w_0 = w_n = 1 by the Möbius
// reparametrisation w_i -> w_i c^i needs c = (w_0 / w_n)^(1/n), an n-th root,
// so exact arithmetic cannot write it (RBG Sec. 6 names this). bguard instead
// multiplies numerator and denominator of the piece by the positive linear
// polynomial f(t) = (1 - t) W(1) + t W(0), W the piece's weight function:
//   c(t) = (X f, Y f) / (W f)
// is the same parametrised curve (pointwise identical), of degree n + 1, with
// end weights W(0) W(1) at both ends, scaled to 1. Every number stays
// rational, Theorem 1 applies unchanged to this representation (positive
// weights: a product of Bernstein polynomials with positive coefficients has
// positive coefficients), and its straight sides get unit weights as RBG
// Sec. 4 needs for C0 continuity with unit-weight straight elements. The cost
// is one degree: rational meshes are of order n_max + 1 (docs/design.md).
//
// This "unit-end-weight form" of the restriction of a curve to [t0, t1] is
// canonical (docs/formats.md): the verifier's rounded mode compares a float
// mesh's rational edges with its nearest doubles. The verifier uses only these
// curve identities, never a construction.
#pragma once

#include <cstddef>
#include <vector>

#include "core/bezier.hpp"
#include "core/curve_set.hpp"
#include "core/rational.hpp"

namespace bguard {

/// Homogeneous control points p*_i = (w_i x_i, w_i y_i, w_i), stored as the
/// planar part `xy` and the weights `w` (RBG eq. 2-3 are de Casteljau on both).
struct HomogeneousCurve {
  Poly<Rational> xy;
  std::vector<Rational> w;
  std::size_t degree() const { return xy.empty() ? 0 : xy.size() - 1; }
};

/// A rational Bézier curve: Euclidean control points and positive weights.
template <class FT>
struct RationalPoly {
  Poly<FT> p;
  std::vector<FT> w;
  std::size_t degree() const { return p.empty() ? 0 : p.size() - 1; }
};

/// The homogeneous form of an input curve over its whole parameter range
/// [0, 1] (unit weights for a polynomial curve).
HomogeneousCurve homogeneous(const InputCurve& c);

/// Degree elevation of the homogeneous form (same parametrised curve).
HomogeneousCurve elevate_to(const HomogeneousCurve& h, std::size_t degree);

/// The restriction to [t0, t1] reparametrised to [0, 1] (reversed if t0 > t1):
/// rational de Casteljau, RBG eqs. 2-3, in homogeneous form.
HomogeneousCurve restrict_to(const HomogeneousCurve& h, const Rational& t0, const Rational& t1);

/// Bisection at t = 1/2 in homogeneous form (left, right).
std::pair<HomogeneousCurve, HomogeneousCurve> bisect(const HomogeneousCurve& h);

/// The unit-end-weight form (header comment): degree n + 1, w_0 = w_{n+1} = 1,
/// same parametrised curve. Precondition: positive weights.
RationalPoly<Rational> unit_end_weight_form(const HomogeneousCurve& h);

/// The Euclidean control points p_i = xy_i / w_i (weights non-zero).
Poly<Rational> euclidean_points(const HomogeneousCurve& h);

/// The Euclidean form: euclidean_points() with the weights as they are.
RationalPoly<Rational> euclidean(const HomogeneousCurve& h);

/// The same curve traversed backwards.
HomogeneousCurve reversed(HomogeneousCurve h);

/// Homogeneous control points with integer coordinates, up to a positive
/// common factor: (x_i, y_i, w_i) = D (w_i x_i, w_i y_i, w_i) of a
/// HomogeneousCurve for some D > 0. A positive factor does not change the
/// curve (RBG Def. 2: numerator and denominator scale alike), so bisection
/// needs no division: de Casteljau with sums, every point then multiplied by
/// the power of two that gives all of them the same factor, and no gcd (only
/// a common power of two is shifted out). The meshing pipeline bisects
/// rational pieces in this form (backends/piece.hpp); its unit-end-weight
/// form is the same as the HomogeneousCurve's (the form is invariant under
/// the factor), reduced once per number.
struct IntegralHomogeneousCurve {
  std::vector<mpz_class> x, y, w;
  std::size_t degree() const { return w.empty() ? 0 : w.size() - 1; }
};

/// The integral form of h (the lcm of its denominators as the factor).
IntegralHomogeneousCurve integral(const HomogeneousCurve& h);

/// Bisection at t = 1/2 (left, right), each half with its own factor.
std::pair<IntegralHomogeneousCurve, IntegralHomogeneousCurve> bisect(const IntegralHomogeneousCurve& h);

/// The numerators and common denominators of the unit-end-weight form of h:
/// point k is (px_k / pw_k, py_k / pw_k), weight k is pw_k / scale
/// (unit_end_weight_form() of any HomogeneousCurve that h is a multiple of,
/// as fractions that are not reduced).
struct UnitEndWeightFractions {
  std::vector<mpz_class> px, py, pw;
  mpz_class scale;
};
UnitEndWeightFractions unit_end_weight_fractions(const IntegralHomogeneousCurve& h);

/// unit_end_weight_form() of h, reduced.
RationalPoly<Rational> unit_end_weight_form(const IntegralHomogeneousCurve& h);

}  // namespace bguard
