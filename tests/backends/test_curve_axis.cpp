// Guardability (BG Def. 3.1) and the curve axis (Def. 3.4), on every backend.
#include "backends/curve_axis.hpp"
#include "tests/backends/backend_types.hpp"

namespace bguard::test {
namespace {

template <class B>
class CurveAxisTest : public ::testing::Test {};
TYPED_TEST_SUITE(CurveAxisTest, AllBackends, BackendName);

TYPED_TEST(CurveAxisTest, GuardableCubicHasExtremeVectorsAndAxisInTheirCone) {
  using B = TypeParam;
  const auto c = poly<B>({{0, 0}, {1, 2}, {3, -1}, {4, 1}});  // s = (1,2), (2,-3), (1,2)
  const auto ax = curve_axis<B>(c);
  ASSERT_TRUE(ax.has_value());
  EXPECT_EQ(ax->s_minus, P<B>(2, -3));
  EXPECT_EQ(ax->s_plus, P<B>(1, 2));
  for (std::size_t i = 0; i + 1 < c.size(); ++i) EXPECT_EQ(B::sign_dot(ax->d, c[i + 1] - c[i]), 1);
  EXPECT_EQ(B::sign_cross(ax->d, ax->n), 1);   // n is counter-clockwise of d
  EXPECT_EQ(B::sign_dot(ax->d, ax->n), 0);     // and perpendicular
  EXPECT_EQ(B::norm(ax->n), typename B::FT(1));  // a unit vector in the 1-norm (Sec. 3.7)
}

TYPED_TEST(CurveAxisTest, NotGuardableWhenVectorsSpanHalfPlaneOrMore) {
  using B = TypeParam;
  // Exactly opposite control vectors: no open half-plane contains both.
  EXPECT_FALSE(curve_axis<B>(poly<B>({{0, 0}, {1, 0}, {0, 0}})));
  // Spread of exactly pi through a perpendicular vector: (1,0), (0,1), (-1,0).
  EXPECT_FALSE(curve_axis<B>(poly<B>({{0, 0}, {1, 0}, {1, 1}, {0, 1}})));
  // A zero control vector (coincident control points).
  EXPECT_FALSE(curve_axis<B>(poly<B>({{0, 0}, {0, 0}, {1, 1}})));
  // Just under pi: (1,0), (0,1), (-1, -1/1000) spans more than pi -> not guardable;
  // (-1, 1/1000) spans less -> guardable.
  EXPECT_FALSE(curve_axis<B>(poly<B>({{0, 0}, {1, 0}, {1, 1}, {0, Rational(999, 1000)}})));
  EXPECT_TRUE(curve_axis<B>(poly<B>({{0, 0}, {1, 0}, {1, 1}, {0, Rational(1001, 1000)}})));
}

TYPED_TEST(CurveAxisTest, StraightCurveHasDegenerateConeAlongItself) {
  using B = TypeParam;
  const auto ax = curve_axis<B>(poly<B>({{0, 0}, {1, 1}, {3, 3}}));
  ASSERT_TRUE(ax.has_value());
  EXPECT_EQ(B::sign_cross(ax->s_minus, ax->s_plus), 0);
  EXPECT_EQ(B::sign_cross(ax->d, P<B>(1, 1)), 0);
}

TYPED_TEST(CurveAxisTest, LoopIsNotGuardableButItsPiecesAreAfterBisection) {
  using B = TypeParam;
  // Control vectors turning through more than pi.
  const auto c = poly<B>({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}});
  EXPECT_FALSE(curve_axis<B>(c));
  auto [l, r] = bisect(c);
  auto [ll, lr] = bisect(l);
  auto [rl, rr] = bisect(r);
  for (const auto* p : {&ll, &lr, &rl, &rr}) EXPECT_TRUE(curve_axis<B>(*p));
}

}  // namespace
}  // namespace bguard::test
