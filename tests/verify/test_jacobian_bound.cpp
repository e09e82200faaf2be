#include <gtest/gtest.h>

#include "test_util.hpp"
#include "verify/jacobian_bound.hpp"

using namespace bguard;
using namespace bguard::verify;
using bguard::verify::test::det_at;
using bguard::verify::test::element;
using bguard::verify::test::P;

namespace {

// Cubic nets in the documented layout: a, (2,1,0), (2,0,1), (1,2,0), (1,1,1),
// (1,0,2), b, (0,2,1), (0,1,2), c. Found by a seeded search; both have
// positive corners and a negative coefficient.
Mesh<Rational> needs_subdivision() {
  return element(3, {P("1", "0"), P("11/8", "1"), P("-1", "1/4"), P("13/8", "3/8"), P("5/4", "9/8"),
                     P("-5/8", "11/4"), P("4", "-3/4"), P("3", "7/8"), P("7/4", "19/8"), P("0", "27/8")});
}
Mesh<Rational> folded() {
  return element(3, {P("1", "1/2"), P("1/8", "1"), P("-1", "3/4"), P("5/2", "-3/4"), P("3/4", "3/4"),
                     P("-1/4", "9/4"), P("15/4", "1/8"), P("13/8", "5/4"), P("15/8", "19/8"), P("1/4", "23/8")});
}

Rational corner(const std::vector<Rational>& c, int m, int which) {
  return which == 0 ? c[bernstein_index(m, m, 0)] : which == 1 ? c[bernstein_index(m, 0, m)] : c[bernstein_index(m, 0, 0)];
}

}  // namespace

TEST(JacobianBound, LinearTriangleIsTwiceItsArea) {
  const Mesh<Rational> m = element(1, {P("0", "0"), P("3", "0"), P("0", "2")});
  const auto c = det_coefficients(m, 0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0], 6);
  const ElementBound b = jacobian_bound(m, 0);
  EXPECT_EQ(b.status, ElementStatus::certified_regular);
  EXPECT_EQ(b.lower_bound, 6.0);
}

TEST(JacobianBound, CoefficientsAgreeWithIndependentEvaluation) {
  const Mesh<Rational> m = needs_subdivision();
  const auto c = det_coefficients(m, 0);
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; i + j <= 4; ++j) {
      const Rational la(i, 4), lb(j, 4), lc = Rational(1) - la - lb;
      EXPECT_EQ(evaluate_bernstein(c, 4, la, lb, lc), det_at(m, la, lb, lc)) << i << " " << j;
    }
  // The integral of det J is the element's area (Green: boundary integral).
  EXPECT_GT(integral_of_bernstein(c, 4), 0);
}

TEST(JacobianBound, GoodElementThatNeedsSubdivision) {
  const Mesh<Rational> m = needs_subdivision();
  const auto c = det_coefficients(m, 0);
  EXPECT_LT(*std::min_element(c.begin(), c.end()), 0) << "precondition: a negative coefficient";
  JacobianStats st;
  const ElementBound b = jacobian_bound(m, 0, {}, &st);
  EXPECT_EQ(b.status, ElementStatus::certified_regular);
  EXPECT_GT(b.subdivisions, 0u);
  EXPECT_GT(b.lower_bound, 0);
  EXPECT_EQ(st.exact_fallbacks, 1u);
  // A budget of zero bisections leaves it undecided, never valid.
  JacobianBoundOptions none;
  none.max_subdivisions = 0;
  EXPECT_EQ(jacobian_bound(m, 0, none).status, ElementStatus::undecided);
}

TEST(JacobianBound, FoldedElementPositiveCornersNegativeInside) {
  const Mesh<Rational> m = folded();
  const auto c = det_coefficients(m, 0);
  for (int k = 0; k < 3; ++k) EXPECT_GT(corner(c, 4, k), 0) << "corner " << k;
  const ElementBound b = jacobian_bound(m, 0);
  EXPECT_EQ(b.status, ElementStatus::certified_irregular);
  EXPECT_GT(b.subdivisions, 0u);
  EXPECT_LT(b.lower_bound, 0);
}

TEST(JacobianBound, InvertedElement) {
  // Clockwise corners: det J < 0 everywhere.
  const Mesh<Rational> m = element(2, {P("0", "0"), P("0", "1/2"), P("1/2", "0"), P("0", "1"), P("1/2", "1/2"), P("1", "0")});
  const ElementBound b = jacobian_bound(m, 0);
  EXPECT_EQ(b.status, ElementStatus::certified_irregular);
  EXPECT_EQ(b.subdivisions, 0u);
  EXPECT_LT(b.lower_bound, 0);
}

TEST(JacobianBound, RationalWithUnitWeightsIsThePolynomialDeterminant) {
  Mesh<Rational> m = needs_subdivision();
  const auto poly = det_coefficients(m, 0);
  m.weights.assign(10, Rational(1));
  const auto rat = det_coefficients(m, 0);  // degree 3n-3 = 6
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; i + j <= 3; ++j) {
      const Rational la(i, 3), lb(j, 3), lc = Rational(1) - la - lb;
      EXPECT_EQ(evaluate_bernstein(rat, 6, la, lb, lc), evaluate_bernstein(poly, 4, la, lb, lc));
    }
  EXPECT_EQ(jacobian_bound(m, 0).status, ElementStatus::certified_regular);
}

TEST(JacobianBound, RationalElementWithZeroOrNegativeWeightIsRejected) {
  for (const char* bad : {"0", "-1/2"}) {
    Mesh<Rational> m = element(2, {P("0", "0"), P("1/2", "0"), P("0", "1/2"), P("1", "0"), P("1/2", "1/2"), P("0", "1")});
    m.weights = {Rational(1), Rational(1), Rational(1), Rational(1), Rational(bad), Rational(1)};
    const ElementBound b = jacobian_bound(m, 0);
    EXPECT_EQ(b.status, ElementStatus::certified_irregular) << bad;
    EXPECT_TRUE(b.nonpositive_weight) << bad;
  }
}

TEST(JacobianBound, RationalQuarterDiscElementIsRegular) {
  // Edge a->b is the exact quarter circle (weights 1, 1/sqrt2 replaced by the
  // rational-parametrisation weights 1, 1, 2 of x^2 + y^2 = 1: (1,0),(1,1),(0,1)
  // with w = (1, 1, 2) is the standard quadratic arc (Farin Ch. 13)).
  Mesh<Rational> m = element(2, {P("1", "0"), P("1", "1"), P("1/2", "0"), P("0", "1"), P("0", "1/2"), P("0", "0")});
  m.weights = {Rational(1), Rational(1), Rational(1), Rational(2), Rational(1), Rational(1)};
  EXPECT_EQ(jacobian_bound(m, 0).status, ElementStatus::certified_regular);
}

// A triangular region of the kind of BG 2020 Fig. 3 (order 3): its edge a->b is a
// regular "mushroom cap" whose tangent is (0, 9/5) at u = 1/5 and (0, -9/5) at
// u = 4/5. Along that edge det J(u) = cross(c'(u), tau_v(u)) with
// tau_v = 3[(1-u)^2 A0 + 2u(1-u) X + u^2 A2], X = p111 - p210 the only term
// depending on the interior control point. At u = 1/5 and 4/5 the X terms have
// equal weights and opposite tangents, so det J(1/5) + det J(4/5) does not depend
// on X; it is proportional to A2.x - A0.x = -1 < 0. Hence no interior control
// point gives a regular cubic map, and the verifier must reject every choice.
TEST(JacobianBound, Fig3RegionIsRejectedForAnyInteriorControlPoint) {
  for (int x = -20; x <= 20; x += 4)
    for (int y = -20; y <= 20; y += 4) {
      const Vec2<Rational> X(Rational(x, 2), Rational(y, 2));
      const Mesh<Rational> m = element(3, {P("0", "0"), P("-8", "1"), P("-1", "-1"), P("9", "1"), X, P("-3", "-2"),
                                           P("1", "0"), P("7", "0"), P("-12", "9"), P("-5", "-1")});
      const Rational s = det_at(m, Rational(4, 5), Rational(1, 5), Rational(0)) +
                         det_at(m, Rational(1, 5), Rational(4, 5), Rational(0));
      ASSERT_LT(s, 0) << "the X-independent certificate";
      const auto c = det_coefficients(m, 0);
      for (int k = 0; k < 3; ++k) ASSERT_GT(corner(c, 4, k), 0) << "corners are fine";
      EXPECT_EQ(jacobian_bound(m, 0).status, ElementStatus::certified_irregular) << x << " " << y;
    }
}
