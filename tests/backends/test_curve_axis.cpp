// Guardability (BG Def. 3.1) and the curve axis (Def. 3.4), on every backend.
#include <cmath>
#include <random>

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

// The short axis (issue 10) on cones of every opening (from 1e-6 rad to just
// under pi, both sides of 90 degrees, every orientation): the three
// conditions of axis_from_cone()'s comment hold exactly, d lies strictly inside
// the feasible cone F (angles in doubles), n is 1-norm unit, and the numbers
// are short. The float backend is asked too (curve_axis() with the
// short choice is only used by the exact backend, but must be valid on both).
TYPED_TEST(CurveAxisTest, ShortAxisSatisfiesTheConditionsInsideTheFeasibleCone) {
  using B = TypeParam;
  using FT = typename B::FT;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> dir(-M_PI, M_PI), logo(-6, std::log10(3.1));
  int checked = 0, found = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double a0 = dir(rng), alpha = std::min(std::pow(10.0, logo(rng)), M_PI - 1e-3);
    const auto on_grid = [](double v) { return std::ldexp(std::nearbyint(std::ldexp(v, 40)), -40); };
    const Vec2<FT> sm{FT(on_grid(std::cos(a0))), FT(on_grid(std::sin(a0)))};
    const Vec2<FT> sp{FT(on_grid(std::cos(a0 + alpha))), FT(on_grid(std::sin(a0 + alpha)))};
    if (B::sign_cross(sm, sp) <= 0) continue;  // rounding closed a tiny cone
    ++checked;
    const auto ax = short_axis<B>(sm, sp);
    if (!ax) continue;
    ++found;
    EXPECT_GT(B::sign_dot(ax->d, sp), 0);
    EXPECT_GT(B::sign_dot(ax->d, sm), 0);
    EXPECT_GT(B::sign_dot(ax->n, sp), 0);
    EXPECT_LT(B::sign_dot(ax->n, sm), 0);
    EXPECT_GT(B::sign_cross(sp, ax->n), 0);
    EXPECT_GT(B::sign_cross(ax->n, Vec2<FT>(-sm)), 0);
    EXPECT_EQ(B::sign_cross(ax->d, ax->n), 1);
    // F = (s^-, s^+) for alpha <= 90 degrees, (perp_cw(s^+), perp(s^-)) beyond.
    const double f0 = alpha <= M_PI / 2 ? a0 : a0 + alpha - M_PI / 2, f1 = alpha <= M_PI / 2 ? a0 + alpha : a0 + M_PI / 2;
    double ad = std::atan2(to_double(ax->d.y), to_double(ax->d.x)) - f0;
    while (ad < -M_PI) ad += 2 * M_PI;
    while (ad > M_PI) ad -= 2 * M_PI;
    EXPECT_GT(ad, 0) << trial;
    EXPECT_LT(ad, f1 - f0) << trial;
    if constexpr (is_exact_number_v<FT>) {
      EXPECT_EQ(B::sign_dot(ax->d, ax->n), 0);  // exactly perpendicular (float: up to rounding)
      EXPECT_EQ(B::norm(ax->n), FT(1));
      // The simplest slope in a window of width ~alpha/2: about log2(1/alpha) bits each.
      EXPECT_LE(std::max(ax->d.y.bits(), ax->n.x.bits()), std::size_t(2 * (8 - std::log2(alpha)))) << trial;
    }
  }
  EXPECT_GT(checked, 1900);
  EXPECT_EQ(found, checked);
}

}  // namespace
}  // namespace bguard::test
