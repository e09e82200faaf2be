// InlineRational against mpq_class: every operation gives the identical
// canonical rational, on values chosen around the inline/heap boundary
// (2^126) as well as the short dyadics and quotients the exact backend makes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/inline_rational.hpp"

using namespace bguard;

namespace {

/// Random rationals: doubles, short quotients, and numbers near 2^(bits).
std::vector<Rational> sample_values(std::mt19937_64& rng, int count) {
  std::vector<Rational> v = {Rational(0), Rational(1), Rational(-1), Rational(1, 3), Rational(-7, 2)};
  std::uniform_real_distribution<double> real(-10, 10);
  std::uniform_int_distribution<int> bits(1, 140), kind(0, 3);
  for (int i = 0; i < count; ++i) {
    switch (kind(rng)) {
      case 0: v.push_back(rational_from_double(real(rng))); break;
      case 1: {
        Rational q(long(rng() % 2001) - 1000, 1 + rng() % 997);
        q.canonicalize();
        v.push_back(q);
        break;
      }
      default: {
        mpz_class n = 1, d = 1;
        mpz_mul_2exp(n.get_mpz_t(), n.get_mpz_t(), bits(rng));
        mpz_mul_2exp(d.get_mpz_t(), d.get_mpz_t(), bits(rng));
        n -= long(rng() % 5);
        d += long(rng() % 7);
        Rational q(n, d);
        q.canonicalize();
        if (rng() % 2) q = -q;
        v.push_back(q);
      }
    }
  }
  return v;
}

}  // namespace

TEST(InlineRational, ArithmeticMatchesGmpExactly) {
  std::mt19937_64 rng(10);
  const auto vals = sample_values(rng, 160);
  std::size_t inline_results = 0, heap_results = 0;
  for (const Rational& x : vals)
    for (const Rational& y : vals) {
      const InlineRational a(x), b(y);
      ASSERT_EQ((a + b).rational(), Rational(x + y)) << x << " + " << y;
      ASSERT_EQ((a - b).rational(), Rational(x - y)) << x << " - " << y;
      const InlineRational p = a * b;
      ASSERT_EQ(p.rational(), Rational(x * y)) << x << " * " << y;
      (p.is_inline() ? inline_results : heap_results) += 1;
      const Rational xy = x * y;
      ASSERT_EQ(p.bits(), std::max(mpz_sizeinbase(xy.get_num_mpz_t(), 2), mpz_sizeinbase(xy.get_den_mpz_t(), 2)));
      ASSERT_EQ(p.denominator_limbs(), mpz_size(xy.get_den_mpz_t()));
      if (y != 0) {
        ASSERT_EQ((a / b).rational(), Rational(x / y)) << x << " / " << y;
      }
      ASSERT_EQ(InlineRational::compare(a, b), cmp(x, y) < 0 ? -1 : (cmp(x, y) > 0 ? 1 : 0)) << x << " ? " << y;
      ASSERT_EQ(a == b, x == y);
    }
  // Both representations were exercised.
  EXPECT_GT(inline_results, 1000u);
  EXPECT_GT(heap_results, 1000u);
}

TEST(InlineRational, SmallCombinationIsTheExactWeightedQuotient) {
  // (c0 x + c1 y + c2 z) / m with the straight elements' weights (degree up
  // to 7): the identical canonical value as GMP, inline, across the 2^126
  // boundary (overflow takes the operator chain) and with heap operands.
  std::mt19937_64 rng(11);
  const auto vals = sample_values(rng, 60);
  std::size_t inline_results = 0, heap_results = 0;
  for (std::size_t s = 0; s + 2 < vals.size(); ++s)
    for (unsigned long m = 1; m <= 7; ++m)
      for (unsigned long i = 0; i <= m; ++i) {
        const unsigned long c[3] = {m - i, i, (s + i) % 3};
        const InlineRational x(vals[s]), y(vals[s + 1]), z(vals[(s * 7 + i) % vals.size()]);
        const InlineRational* q[3] = {&x, &y, &z};
        const Rational want = Rational(Rational(c[0] * vals[s]) + Rational(c[1] * vals[s + 1]) +
                                       Rational(c[2] * z.rational())) / Rational(long(m));
        for (int k = 2; k <= 3; ++k) {
          const InlineRational got = InlineRational::small_combination(q, c, k, m);
          const Rational w = k == 3 ? want : Rational(Rational(c[0] * vals[s] + c[1] * vals[s + 1]) / Rational(long(m)));
          ASSERT_EQ(got.rational(), w) << vals[s] << ", " << vals[s + 1] << ", k " << k << ", m " << m << ", i " << i;
          ASSERT_EQ(got.is_inline(), InlineRational(w).is_inline());
          (got.is_inline() ? inline_results : heap_results) += 1;
        }
      }
  EXPECT_GT(inline_results, 100u);
  EXPECT_GT(heap_results, 100u);
  // Exact values: the uniform points of [1/4, 3/8] for n = 3, and 0.
  const InlineRational a(Rational(1, 4)), b(Rational(3, 8));
  const InlineRational* ab[2] = {&a, &b};
  const unsigned long w1[2] = {2, 1}, w0[2] = {0, 0};
  EXPECT_EQ(InlineRational::small_combination(ab, w1, 2, 3).rational(), Rational(7, 24));
  EXPECT_EQ(InlineRational::small_combination(ab, w0, 2, 3).rational(), Rational(0));
}

TEST(InlineRational, ValuesComeBackInlineWhenTheyFitAgain) {
  mpz_class big = 1;
  mpz_mul_2exp(big.get_mpz_t(), big.get_mpz_t(), 200);
  const InlineRational h{Rational(big)};
  EXPECT_FALSE(h.is_inline());
  const InlineRational q = h / InlineRational{Rational(big)};
  EXPECT_TRUE(q.is_inline());
  EXPECT_EQ(q.rational(), Rational(1));
}

TEST(InlineRational, DoublesAreExactAndIntervalsEnclose) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> real(-1e6, 1e6);
  for (int i = 0; i < 2000; ++i) {
    const double v = i == 0 ? 5e-324 : (i == 1 ? 1e300 : real(rng) * std::pow(2.0, int(rng() % 200) - 100));
    const InlineRational a(v);
    ASSERT_EQ(a.rational(), rational_from_double(v));
    const auto [lo, hi] = a.interval();
    ASSERT_LE(lo, v);
    ASSERT_GE(hi, v);
    if (a.is_inline()) {
      ASSERT_EQ(lo, hi);  // an inline double's interval is the point itself
    }
    const InlineRational t = a / InlineRational(3);
    const auto iv = t.interval();
    ASSERT_LE(Rational(rational_from_double(iv.first)), t.rational());
    ASSERT_GE(Rational(rational_from_double(iv.second)), t.rational());
    if (!exact_double(t.rational())) {
      ASSERT_LT(iv.first, iv.second);
    }
  }
}

TEST(InlineRational, SimplestBetweenIsGmpsSimplestBetween) {
  std::mt19937_64 rng(7);
  const auto vals = sample_values(rng, 120);
  std::size_t checked = 0;
  for (const Rational& x : vals)
    for (const Rational& y : vals) {
      if (!(x < y)) continue;
      ASSERT_EQ(InlineRational::simplest_between(InlineRational(x), InlineRational(y)).rational(), simplest_between(x, y))
          << x << " .. " << y;
      ++checked;
    }
  EXPECT_GT(checked, 5000u);
}

// The gcd's shortcuts (powers of two, one Euclid step for very unequal
// lengths, the 64-bit loop) against mpz_gcd, on operands of every length
// pair up to 2^126 and with small factors in common.
TEST(InlineRational, GcdMatchesGmpOnEveryLengthPair) {
  std::mt19937_64 rng(17);
  using u128 = InlineRational::u128;
  auto random_bits = [&](int bits) {
    u128 v = (u128(rng()) << 64) | rng();
    if (bits < 128) v &= (u128(1) << bits) - 1;
    return v | (u128(1) << (bits - 1));  // exactly `bits` long
  };
  auto to_mpz = [](u128 v) {
    mpz_class z(static_cast<unsigned long>(v >> 64));
    z <<= 64;
    z += static_cast<unsigned long>(v);
    return z;
  };
  int checked = 0;
  for (int la = 1; la <= 126; la += 5)
    for (int lb = 1; lb <= 126; lb += 3)
      for (int rep = 0; rep < 4; ++rep) {
        u128 a = random_bits(la), b = random_bits(lb);
        if (rep == 1) a *= 3, b *= 3;  // a common odd factor
        if (rep == 2) a <<= std::min(2, 127 - la), b <<= std::min(2, 127 - lb);  // a common power of two
        if (rep == 3) b = u128(1) << (lb - 1);  // a dyadic denominator
        mpz_class g;
        mpz_gcd(g.get_mpz_t(), to_mpz(a).get_mpz_t(), to_mpz(b).get_mpz_t());
        ASSERT_EQ(to_mpz(InlineRational::gcd(a, b)), g) << la << " " << lb << " " << rep;
        ASSERT_EQ(to_mpz(InlineRational::gcd(b, a)), g);
        ++checked;
      }
  EXPECT_EQ(checked, 26 * 42 * 4);
  EXPECT_EQ(InlineRational::gcd(0, 12), 12u);
  EXPECT_EQ(InlineRational::gcd(12, 0), 12u);
  EXPECT_EQ(InlineRational::gcd(u128(1) << 100, 3), 1u);
}

// nearest() has a shortcut for dyadics n / 2^k whose numerator has more than
// 53 bits (the float optimisation's subdivided nets): the same double as
// GMP's correctly rounded nearest_double, ties included.
TEST(InlineRational, NearestOfLongDyadicsIsGmpsNearest) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> nbits(54, 125), kbits(0, 126);
  int shortcut = 0, ties = 0;
  for (int i = 0; i < 20000; ++i) {
    mpz_class n = 0;
    const int b = nbits(rng);
    for (int j = 0; j < b; j += 32) n = (n << 32) + mpz_class(static_cast<unsigned long>(rng() & 0xffffffffu));
    n >>= int(mpz_sizeinbase(n.get_mpz_t(), 2)) > b ? int(mpz_sizeinbase(n.get_mpz_t(), 2)) - b : 0;
    if (i % 3 == 0) {
      // An exact tie: 53 bits, then a 1, then zeros (or the 54th bit alone).
      n >>= std::max(0, b - 54);
      n |= 1;
      n <<= std::max(0, b - 54);
      ++ties;
    }
    if (rng() % 2) n = -n;
    mpz_class d = 1;
    d <<= kbits(rng);
    Rational q(n, d);
    q.canonicalize();
    const InlineRational a(q);
    if (!a.is_inline()) continue;
    if (!exact_double(q)) ++shortcut;
    ASSERT_EQ(a.nearest(), nearest_double(q)) << q.get_str();
  }
  EXPECT_GT(shortcut, 15000);
  EXPECT_GT(ties, 6000);
}
