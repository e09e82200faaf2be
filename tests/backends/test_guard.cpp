// Guard construction and envelopes (BG Sec. 3.2, Defs. 3.3-3.5), on every backend.
#include "backends/piece.hpp"
#include "tests/backends/backend_types.hpp"

namespace bguard::test {
namespace {

template <class B>
class GuardTest : public ::testing::Test {};
TYPED_TEST_SUITE(GuardTest, AllBackends, BackendName);

template <class B>
Piece<B> guarded(Poly<typename B::FT> c, bool left = true, bool right = true) {
  Piece<B> p;
  p.c = std::move(c);
  p.guard_left = left;
  p.guard_right = right;
  p.w_hat = B::norm(p.c.front() - p.c.back());
  EXPECT_TRUE(make_guarded(p, B::from_rational(Rational(1, 100))));
  return p;
}

/// Is v inside the closed convex counter-clockwise polygon e (exact)?
template <class B>
bool inside(const Envelope<typename B::FT>& e, const Vec2<typename B::FT>& v) {
  for (std::size_t i = 0; i < 4; ++i)
    if (e[i] != e[(i + 1) % 4] && B::orientation(e[i], e[(i + 1) % 4], v) < 0) return false;
  return true;
}

TYPED_TEST(GuardTest, ArcGuardIsTangentIntersectionPlusScaledNormalOffset) {
  using B = TypeParam;
  using FT = typename B::FT;
  // Quadratic arc (0,0) (1,1) (2,0): s^- = (1,-1), s^+ = (1,1), d = (1,0), n = (0,1).
  const Piece<B> p = guarded<B>(poly<B>({{0, 0}, {1, 1}, {2, 0}}));
  EXPECT_EQ(p.left.axis.d, P<B>(1, 0));
  EXPECT_EQ(p.left.axis.n, P<B>(0, 1));
  // x = L^+ (through p0 along (1,1)) cap L^- (through p2 along (1,-1)) = (1,1).
  EXPECT_EQ(p.left.x, P<B>(1, 1));
  // o = x + mu w^2 / w_hat n, w = w_hat = 2 (1-norm): offset 1/100 * 2 = 1/50.
  EXPECT_EQ(p.left.o, (Vec2<FT>{B::from_rational(1), FT(B::from_rational(1) + B::from_rational(Rational(1, 50)))}));
  // The right guard is the same construction on the reversed curve:
  // its x is the other parallelogram corner (1,-1), pushed down.
  EXPECT_EQ(p.right.x, P<B>(1, -1));
  EXPECT_EQ(B::compare(p.right.o.y, B::from_rational(-1)), -1);
  EXPECT_EQ(p.height, FT(p.left.o.y - p.right.o.y));
}

TYPED_TEST(GuardTest, EnvelopeContainsControlPolygonAndOnlyTheEndpointsOnItsBoundary) {
  using B = TypeParam;
  for (const auto& c : {poly<B>({{0, 0}, {1, 2}, {3, -1}, {4, 1}}), poly<B>({{0, 0}, {1, 3}, {2, 3}, {3, 0}}),
                        poly<B>({{0, 0}, {1, 0}, {2, 0}})}) {
    const Piece<B> p = guarded<B>(c);
    for (const auto& v : c) EXPECT_TRUE(inside<B>(p.envelope, v));
    // Strictly inside except for the endpoints (Def. 3.5).
    for (std::size_t i = 1; i + 1 < c.size(); ++i)
      for (std::size_t e = 0; e < 4; ++e)
        EXPECT_EQ(B::orientation(p.envelope[e], p.envelope[(e + 1) % 4], c[i]), 1);
  }
}

TYPED_TEST(GuardTest, StraightCurveUsesTheMidpoint) {
  using B = TypeParam;
  const Piece<B> p = guarded<B>(poly<B>({{0, 0}, {1, 0}, {2, 0}}));
  EXPECT_EQ(p.left.x, P<B>(1, 0));
  EXPECT_EQ(p.right.x, P<B>(1, 0));
  EXPECT_EQ(B::compare(p.left.o.y, 0), 1);
  EXPECT_EQ(B::compare(p.right.o.y, 0), -1);
}

TYPED_TEST(GuardTest, OneSidedEnvelopeKeepsTheUnguardedParallelogramCorner) {
  using B = TypeParam;
  const Piece<B> p = guarded<B>(poly<B>({{0, 0}, {1, 1}, {2, 0}}), true, false);
  EXPECT_EQ(p.envelope[1], p.right.x);  // unguarded right side
  EXPECT_EQ(p.envelope[3], p.left.o);
}

TYPED_TEST(GuardTest, GuardOffsetShrinksQuadraticallyUnderBisection) {
  using B = TypeParam;
  using FT = typename B::FT;
  // Lemma 3.7: o - x = mu w^2 / w_hat n with w_hat fixed, so halving w quarters the offset.
  Piece<B> p = guarded<B>(poly<B>({{0, 0}, {1, 0}, {2, 0}}));
  auto [a, b] = bisect_piece(p);
  ASSERT_TRUE(make_guarded(a, B::from_rational(Rational(1, 100))));
  const FT full = p.left.o.y - p.left.x.y, half = a.left.o.y - a.left.x.y;
  EXPECT_EQ(full, FT(4) * half);
  EXPECT_EQ(a.s1, Rational(1, 2));
  EXPECT_EQ(b.s0, Rational(1, 2));
}

}  // namespace
}  // namespace bguard::test

namespace bguard::test {
namespace {
TYPED_TEST(GuardTest, ReversedAxisIsTheNegatedAxis) {
  using B = TypeParam;
  // make_guarded derives the right side's axis by negation; it must equal
  // curve_axis() of the reversed curve, for narrow and for wide cones.
  for (const auto& c : {poly<B>({{0, 0}, {1, 2}, {3, -1}, {4, 1}}), poly<B>({{0, 0}, {1, 3}, {0, 3}}),
                        poly<B>({{0, 0}, {4, 1}, {1, 0}}), poly<B>({{0, 0}, {1, 0}, {2, 0}})}) {
    const auto ax = curve_axis<B>(c), rax = curve_axis<B>(reversed(c));
    ASSERT_TRUE(ax && rax);
    EXPECT_EQ(rax->s_minus, -ax->s_minus);
    EXPECT_EQ(rax->s_plus, -ax->s_plus);
    EXPECT_EQ(rax->d, -ax->d);
    EXPECT_EQ(rax->n, -ax->n);
  }
}
}  // namespace
}  // namespace bguard::test
