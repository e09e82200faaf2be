// Steps (4) and (5): control nets of curved (Sec. 3.3.1) and straight (Sec.
// 3.3.2) elements satisfy the Prop. 3.9 premise and interpolate their edges
// exactly, on every backend and for degrees 1 to 10; the exact verifier
// certifies each such element regular (and the folded one irregular).
#include <random>

#include "backends/curved_element.hpp"
#include "backends/net_sectors.hpp"
#include "backends/piece.hpp"
#include "backends/straight_element.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/jacobian_bound.hpp"

namespace bguard::test {
namespace {

template <class B>
class ElementTest : public ::testing::Test {};
TYPED_TEST_SUITE(ElementTest, AllBackends, BackendName);

/// The oracle's verdict (verify/, exact) on a single element with this net:
/// Prop. 3.9 is sufficient for regularity, so every net that satisfies its
/// premise must be certified regular.
template <class FT>
verify::ElementStatus oracle(const std::vector<Vec2<FT>>& net, int n) {
  Mesh<Rational> m;
  m.degree = n;
  m.triangles = {{0, 1, 2}};
  for (const auto& p : net) m.control_points.push_back(convert<Rational>(p));
  return verify::jacobian_bound(m, 0).status;
}

/// A random guardable curve of degree n: control vectors with positive x and
/// slopes in (-3, 3), coordinates on a 1/64 grid (exact doubles).
template <class B>
Poly<typename B::FT> random_guardable(int n, std::mt19937& rng) {
  std::uniform_int_distribution<int> dx(8, 64), dy(-190, 190);
  Poly<typename B::FT> c{P<B>(0, 0)};
  for (int i = 0; i < n; ++i) {
    const int x = dx(rng);
    const int y = std::max(-3 * x + 1, std::min(3 * x - 1, dy(rng)));
    c.push_back(P<B>(convert<Rational>(c.back()).x + Rational(x, 64), convert<Rational>(c.back()).y + Rational(y, 64)));
  }
  return c;
}

TYPED_TEST(ElementTest, CurvedNetsSatisfyProp39AndInterpolateTheCurve) {
  using B = TypeParam;
  using FT = typename B::FT;
  std::mt19937 rng(20200703);
  int checked = 0;
  for (int n = 1; n <= 10; ++n)
    for (int trial = 0; trial < 12; ++trial) {
      Piece<B> p;
      p.c = random_guardable<B>(n, rng);
      p.w_hat = B::norm(p.c.front() - p.c.back());
      ASSERT_TRUE(make_guarded(p, B::from_rational(Rational(1, 100))));
      for (int side = 0; side < 2; ++side) {
        const Poly<FT> c = side == 0 ? p.c : reversed(p.c);
        std::vector<Vec2<FT>> net(triangle_point_count(n));
        ASSERT_TRUE(curved_element_net<B>(c, side == 0 ? p.left : p.right, net.data()));
        EXPECT_TRUE(satisfies_prop39<B>(net.data(), n)) << "degree " << n << " trial " << trial << " side " << side;
        EXPECT_EQ(oracle(net, n), verify::ElementStatus::certified_regular) << "degree " << n << " trial " << trial;
        // Edge a -> b is the curve itself, corner c is the guard.
        for (int t = 0; t <= n; ++t) EXPECT_EQ(net[bernstein_index(n, n - t, t)], c[t]);
        EXPECT_EQ(net[bernstein_index(n, 0, 0)], (side == 0 ? p.left : p.right).o);
        ++checked;
      }
    }
  EXPECT_EQ(checked, 240);
}

TYPED_TEST(ElementTest, StraightNetWithMonotoneNonUniformEdgeSatisfiesProp39) {
  using B = TypeParam;
  using V = Vec2<typename B::FT>;
  for (int n = 1; n <= 8; ++n) {
    const V a = P<B>(0, 0), b = P<B>(4, 0), c = P<B>(1, 3);
    std::vector<V> net(triangle_point_count(n));
    // Edge a -> b: strictly monotone, clustered toward a (t^2 spacing).
    for (int t = 0; t <= n; ++t) net[bernstein_index(n, n - t, t)] = P<B>(Rational(4 * t * t, n * n), 0);
    const auto bc = linear_edge<B>(b, c, n), ca = linear_edge<B>(c, a, n);
    for (int t = 0; t <= n; ++t) {
      net[bernstein_index(n, 0, n - t)] = bc[t];
      net[bernstein_index(n, t, 0)] = ca[t];
    }
    straight_element_interior<B>(a, b, c, n, net.data());
    EXPECT_TRUE(satisfies_prop39<B>(net.data(), n)) << "degree " << n;
    EXPECT_EQ(oracle(net, n), verify::ElementStatus::certified_regular) << "degree " << n;
  }
}

TYPED_TEST(ElementTest, Prop39RejectsAFoldedNet) {
  using B = TypeParam;
  // Quadratic net whose edge midpoint on a->b is pulled across corner c.
  std::vector<Vec2<typename B::FT>> net(6);
  net[bernstein_index(2, 2, 0)] = P<B>(0, 0);
  net[bernstein_index(2, 0, 2)] = P<B>(2, 0);
  net[bernstein_index(2, 0, 0)] = P<B>(1, 1);
  net[bernstein_index(2, 1, 1)] = P<B>(1, 3);  // between a and b, far above c
  net[bernstein_index(2, 0, 1)] = P<B>(Rational(3, 2), Rational(1, 2));
  net[bernstein_index(2, 1, 0)] = P<B>(Rational(1, 2), Rational(1, 2));
  EXPECT_FALSE(satisfies_prop39<B>(net.data(), 2));
  EXPECT_EQ(oracle(net, 2), verify::ElementStatus::certified_irregular);  // really folded, not just unproven
}

}  // namespace
}  // namespace bguard::test
