#include <gtest/gtest.h>

#include "core/bezier.hpp"

using namespace bguard;
using Q = Rational;

namespace {
Poly<Q> cubic() { return {{Q(0), Q(0)}, {Q(1), Q(2)}, {Q(3), Q(-1)}, {Q(4), Q(1)}}; }
}  // namespace

TEST(Bezier, BisectionMatchesEvaluationExactly) {
  const auto [l, r] = bisect(cubic());
  EXPECT_EQ(l.back(), evaluate(cubic(), Q(1, 2)));
  EXPECT_EQ(r.front(), l.back());
  // The left half evaluated at 1/2 is the original at 1/4.
  EXPECT_EQ(evaluate(l, Q(1, 2)), evaluate(cubic(), Q(1, 4)));
  EXPECT_EQ(evaluate(r, Q(1, 3)), evaluate(cubic(), Q(2, 3)));
}

TEST(Bezier, RestrictAndReverse) {
  const Poly<Q> s = restrict_to(cubic(), Q(1, 4), Q(3, 5));
  EXPECT_EQ(s.front(), evaluate(cubic(), Q(1, 4)));
  EXPECT_EQ(s.back(), evaluate(cubic(), Q(3, 5)));
  EXPECT_EQ(evaluate(s, Q(1, 2)), evaluate(cubic(), Q(Q(1, 4) + Q(1, 2) * (Q(3, 5) - Q(1, 4)))));
  const Poly<Q> rev = restrict_to(cubic(), Q(3, 5), Q(1, 4));
  ASSERT_EQ(rev.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(rev[i], s[s.size() - 1 - i]);
}

TEST(Bezier, DegreeElevationPreservesTheCurve) {
  const Poly<Q> e = elevate_to(cubic(), 7);
  ASSERT_EQ(e.size(), 8u);
  for (Q t : {Q(0), Q(1, 7), Q(1, 2), Q(5, 6), Q(1)}) EXPECT_EQ(evaluate(e, t), evaluate(cubic(), t));
}

TEST(Bezier, DoubleInstantiation) {
  const Poly<double> c = convert_poly<double>(cubic());
  const auto [l, r] = bisect(c);
  EXPECT_DOUBLE_EQ(l.back().x, 2.0);
  EXPECT_DOUBLE_EQ(r.back().y, 1.0);
}
