// Steps (4) and (5): control nets of curved (Sec. 3.3.1) and straight (Sec.
// 3.3.2) elements satisfy the Prop. 3.9 premise and interpolate their edges
// exactly, on every backend and for degrees 1 to 10; the exact verifier
// certifies each such element regular (and the folded one irregular).
#include <random>

#include "backends/construction_bg.hpp"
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

/// Bits of the longest numerator or denominator of a net (0 for doubles).
template <class FT>
std::size_t net_bits(const std::vector<Vec2<FT>>& net) {
  std::size_t b = 0;
  if constexpr (is_exact_number_v<FT>)
    for (const auto& p : net) b = std::max({b, p.x.bits(), p.y.bits()});
  return b;
}

// The net the `bg` construction writes (exact: the short certified net of
// short_curved_net.hpp, float: the paper's): certified regular by the
// oracle, the curve as first row, the guard as tip, and both straight sides
// exactly on their segments with strictly monotone points (what the
// adjacent straight elements of Sec. 3.3.2 need). Exact: every net shorter
// than the paper's net on the same guard, with the short axis and guards.
TYPED_TEST(ElementTest, ConstructionNetsAreCertifiedWithStraightMonotoneSides) {
  using B = TypeParam;
  using FT = typename B::FT;
  using V = Vec2<FT>;
  std::mt19937 rng(20261220);
  ConstructionContext<B> ctx;
  ctx.mu = B::from_rational(Rational(1, 100));
  int checked = 0, shorter = 0;
  std::size_t max_short_bits = 0, short_total = 0, paper_total = 0;
  for (int n = 2; n <= 10; ++n)
    for (int trial = 0; trial < 12; ++trial) {
      Piece<B> p;
      p.c = random_guardable<B>(n, rng);
      p.w_hat = B::norm(p.c.front() - p.c.back());
      ASSERT_TRUE(BgConstruction<B>::make_guarded(p, ctx));
      for (int side = 0; side < 2; ++side) {
        const Poly<FT> c = side == 0 ? p.c : reversed(p.c);
        const SideGuard<B>& g = side == 0 ? p.left : p.right;
        std::vector<V> net(triangle_point_count(n));
        ASSERT_EQ(BgConstruction<B>::element(p, side, ctx, net.data(), nullptr, false), "");
        EXPECT_TRUE(satisfies_prop39<B>(net.data(), n)) << "degree " << n << " trial " << trial;
        EXPECT_EQ(oracle(net, n), verify::ElementStatus::certified_regular) << "degree " << n << " trial " << trial;
        for (int t = 0; t <= n; ++t) EXPECT_EQ(net[bernstein_index(n, n - t, t)], c[t]);
        EXPECT_EQ(net[bernstein_index(n, 0, 0)], g.o);
        // Sides p_0 -> o (index (n - t, 0)) and p_n -> o (index (0, n - t)).
        for (int s = 0; s < 2; ++s) {
          const V& from = s == 0 ? c.front() : c.back();
          const V e = g.o - from;
          FT prev(-1);
          for (int t = 0; t <= n; ++t) {
            const V& q = net[s == 0 ? bernstein_index(n, n - t, 0) : bernstein_index(n, 0, n - t)];
            if constexpr (is_exact_number_v<FT>)  // float: on the segment up to rounding
              EXPECT_EQ(B::orientation(from, g.o, q), 0) << "degree " << n << " side point " << t;
            const FT along = dot(q - from, e);
            EXPECT_GT(B::compare(along, prev), 0) << "degree " << n << " side point " << t;
            prev = along;
          }
        }
        if constexpr (is_exact_number_v<FT>) {
          std::vector<V> paper(triangle_point_count(n));
          ASSERT_TRUE(curved_element_net<B>(c, g, paper.data()));
          const std::size_t bits = net_bits(net);
          if (bits < net_bits(paper)) ++shorter;
          short_total += bits;
          paper_total += net_bits(paper);
          max_short_bits = std::max(max_short_bits, bits);
        }
        ++checked;
      }
    }
  EXPECT_EQ(checked, 216);
  if constexpr (is_exact_number_v<FT>) {
    // These inputs are short (a 1/64 grid), so the paper's quadratic nets are
    // short too and the grid's can be longer; from degree 3 on the short net
    // wins on nearly every element, and over all of them.
    std::printf("[ bits     ] short nets %zu / paper nets %zu (sum of longest), %d of 216 shorter, max %zu\n",
                short_total, paper_total, shorter, max_short_bits);
    EXPECT_LT(short_total * 10, paper_total * 6);  // 7011 vs 13066 here
    EXPECT_GE(shorter, 190);  // 195 here
    EXPECT_LE(max_short_bits, 64u);
  }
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
