// The backends' filtered predicates are exact: on random and on exactly
// degenerate (collinear, parallel, perpendicular) inputs they agree with the
// sign of the exact rational expression, and the counters record fallbacks.
#include <random>

#include "backends/predicate_stats.hpp"
#include "tests/backends/backend_types.hpp"

namespace bguard::test {
namespace {

template <class B>
class PredicateTest : public ::testing::Test {};
TYPED_TEST_SUITE(PredicateTest, AllBackends, BackendName);

int exact_sign(const Rational& v) { return sgn(v); }

TYPED_TEST(PredicateTest, AgreeWithExactRationalSigns) {
  using B = TypeParam;
  using V = Vec2<typename B::FT>;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-1e3, 1e3);
  std::uniform_int_distribution<int> small(-8, 8);
  predicate_stats() = {};
  int degenerate = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // p, q random; r on the line p q (degenerate) in half the trials, nudged by an ulp in some.
    const V p = P<B>(rational_from_double(coord(rng)), rational_from_double(coord(rng)));
    const V q = P<B>(rational_from_double(coord(rng)), rational_from_double(coord(rng)));
    V r;
    if (trial % 2 == 0) {
      const Rational t(small(rng), 4);
      const auto pe = convert<Rational>(p), qe = convert<Rational>(q);
      r = P<B>(pe.x + t * (qe.x - pe.x), pe.y + t * (qe.y - pe.y));
      if (trial % 4 == 0) r.x = B::from_rational(rational_from_double(std::nextafter(to_double(r.x), 1e9)));
    } else {
      r = P<B>(rational_from_double(coord(rng)), rational_from_double(coord(rng)));
    }
    const auto pe = convert<Rational>(p), qe = convert<Rational>(q), re = convert<Rational>(r);
    const int o = exact_sign(Rational((qe.x - pe.x) * (re.y - pe.y) - (qe.y - pe.y) * (re.x - pe.x)));
    degenerate += o == 0;
    ASSERT_EQ(B::orientation(p, q, r), o) << trial;
    const V u = q - p, w = r - p;
    const auto ue = convert<Rational>(u), we = convert<Rational>(w);
    ASSERT_EQ(B::sign_cross(u, w), exact_sign(cross(ue, we))) << trial;
    ASSERT_EQ(B::sign_dot(u, w), exact_sign(dot(ue, we))) << trial;
    ASSERT_EQ(B::sign_dot(u, perp(u)), 0);
    ASSERT_EQ(B::sign_cross(u, Vec2<typename B::FT>(u.x * 2, u.y * 2)), 0);
  }
  EXPECT_GT(degenerate, 1000);  // the degenerate cases really were exercised
  EXPECT_GT(predicate_stats().exact_fallbacks, 0u);
  EXPECT_LT(predicate_stats().exact_fallbacks, predicate_stats().invocations);
}

}  // namespace
}  // namespace bguard::test

namespace bguard::test {
namespace {
TEST(ExactIntervals, EncloseEveryRational) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<long long> num(-(1LL << 62), 1LL << 62), den(1, 1LL << 62);
  for (int trial = 0; trial < 20000; ++trial) {
    Rational q(mpz_class(std::to_string(num(rng))) * mpz_class(std::to_string(num(rng))),
               mpz_class(std::to_string(den(rng))));
    q.canonicalize();
    if (trial % 3 == 0) q = q / Rational(mpz_class(1) << (trial % 900));  // tiny, down to subnormal range
    if (trial % 7 == 0) q = rational_from_double(q.get_d());             // exactly a double
    const auto [lo, hi] = ExactBackend::to_interval(q);
    ASSERT_LE(lo, hi);
    ASSERT_LE(rational_from_double(lo), q) << trial;
    ASSERT_GE(rational_from_double(hi), q) << trial;
    if (trial % 7 == 0) ASSERT_TRUE(rational_from_double(lo) == q || rational_from_double(hi) == q) << trial;
  }
  EXPECT_EQ(ExactBackend::to_interval(Rational(0)), std::make_pair(0.0, 0.0));
}
}  // namespace
}  // namespace bguard::test
