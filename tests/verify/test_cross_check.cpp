// Issue 3 acceptance: on random regular and irregular elements of degrees 1-8,
// the exact lower bound never exceeds the densely sampled minimum of det J, and
// certification agrees with sampling wherever sampling has a clear margin.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "test_util.hpp"

using namespace bguard;
using namespace bguard::verify;
using bguard::verify::test::det_at;

namespace {
/// One element of degree n: the affine positions of an equilateral-ish
/// reference, each coordinate perturbed by up to amp / (16 n) (small amp:
/// regular elements, large: irregular ones), then mapped by (x, y) ->
/// (ox + s x, oy + s sy y).
Mesh<Rational> random_element(int n, int amp, std::mt19937& rng, const Rational& ox = 0, const Rational& oy = 0,
                              const Rational& s = 1, const Rational& sy = 1) {
  std::uniform_int_distribution<int> d(-amp, amp);
  Mesh<Rational> m;
  m.degree = n;
  m.triangles = {{0, 1, 2}};
  for (int i = n; i >= 0; --i)
    for (int j = n - i; j >= 0; --j) {
      const int k = n - i - j;
      const Rational x = Rational(2 * j + k, 2 * n) + Rational(d(rng), 16 * n);
      const Rational y = Rational(k, n) + Rational(d(rng), 16 * n);
      m.control_points.push_back({ox + s * x, oy + s * sy * y});
    }
  return m;
}
}  // namespace

TEST(CrossCheck, RandomElementsDegrees1To8) {
  std::mt19937 rng(20240601);
  std::size_t agree_regular = 0, agree_irregular = 0, no_margin = 0;
  for (int n = 1; n <= 8; ++n) {
    const int samples = n <= 4 ? 10 : 6;  // grid resolution; det J sampled exactly
    for (int trial = 0; trial < 24; ++trial) {
      const int amp = trial % 3 == 0 ? 1 : (trial % 3 == 1 ? 4 : 24);
      const Mesh<Rational> m = random_element(n, amp, rng);
      const ElementBound b = jacobian_bound(m, 0);
      Rational smin, smax;
      bool first = true;
      for (int i = 0; i <= samples; ++i)
        for (int j = 0; i + j <= samples; ++j) {
          const Rational la(i, samples), lb(j, samples), lc = Rational(1) - la - lb;
          const Rational v = det_at(m, la, lb, lc);
          if (first || v < smin) smin = v;
          if (first || v > smax) smax = v;
          first = false;
        }
      // The bound is rigorous: never above any sampled value.
      ASSERT_LE(Rational(b.lower_bound), smin) << "degree " << n << " trial " << trial;
      const Rational margin = abs(smax) / 4;
      if (smin < -margin / 100) {
        EXPECT_EQ(b.status, ElementStatus::certified_irregular) << "degree " << n << " trial " << trial;
        ++agree_irregular;
      } else if (smin > margin) {
        EXPECT_EQ(b.status, ElementStatus::certified_regular) << "degree " << n << " trial " << trial;
        ++agree_regular;
      } else {
        ++no_margin;
        EXPECT_NE(b.status == ElementStatus::certified_regular && smin <= 0, true);
      }
    }
  }
  EXPECT_GT(agree_regular, 40u);
  EXPECT_GT(agree_irregular, 20u);
  std::printf("cross-check: %zu regular, %zu irregular agree; %zu without a clear margin\n", agree_regular,
              agree_irregular, no_margin);
}

// The fixed-point stage (jacobian_bound.hpp) on elements the double filter
// cannot see: the random nets above shrunk by 2^-100 (and for thin ones also
// squashed by 2^-60 in y) and moved to (1/3, 2/3), where they lie far below
// one ulp. Its verdict must match the exact path (filter off) and its lower
// bound must not exceed the exact minimum coefficient.
TEST(CrossCheck, FixedPointStageAgreesWithExactOnTinyAndThinElements) {
  std::mt19937 rng(77);
  std::size_t by_fixed_point = 0, irregular = 0;
  for (int n = 1; n <= 6; ++n)
    for (int trial = 0; trial < 12; ++trial) {
      const int amp = trial % 3 == 0 ? 1 : (trial % 3 == 1 ? 4 : 24);
      const Rational tiny = Rational(1) / Rational(mpz_class(1) << 100);
      const Rational squash = trial % 2 ? Rational(1) / Rational(mpz_class(1) << 60) : Rational(1);
      const Mesh<Rational> m = random_element(n, amp, rng, Rational(1, 3), Rational(2, 3), tiny, squash);
      JacobianStats st;
      const ElementBound b = jacobian_bound(m, 0, {}, &st);
      JacobianBoundOptions exact_only;
      exact_only.use_filter = false;
      const ElementBound e = jacobian_bound(m, 0, exact_only);
      SCOPED_TRACE("degree " + std::to_string(n) + " trial " + std::to_string(trial));
      EXPECT_EQ(st.filter_certified, 0u);  // below one ulp: doubles see a point
      ASSERT_EQ(b.status == ElementStatus::certified_regular, e.status == ElementStatus::certified_regular);
      if (st.fixed_point_certified) {
        ++by_fixed_point;
        EXPECT_EQ(st.exact_fallbacks, 0u);
        const std::vector<Rational> coeffs = det_coefficients(m, 0);
        const Rational exact_min = *std::min_element(coeffs.begin(), coeffs.end());
        EXPECT_GT(b.lower_bound, 0);
        EXPECT_LE(Rational(b.lower_bound), exact_min);
      }
      if (e.status == ElementStatus::certified_irregular) {
        ++irregular;
        EXPECT_EQ(b.status, e.status);
      }
    }
  EXPECT_GT(by_fixed_point, 20u);
  EXPECT_GT(irregular, 5u);
}
