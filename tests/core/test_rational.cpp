#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/rational.hpp"
#include "core/rational_bezier.hpp"

using namespace bguard;

TEST(Rational, ParsesIntegersAndFractions) {
  EXPECT_EQ(*parse_rational_string("3/6"), Rational(1, 2));
  EXPECT_EQ(*parse_rational_string("-7"), Rational(-7));
  EXPECT_EQ(*parse_rational_string("+10/4"), Rational(5, 2));
  EXPECT_EQ(*parse_rational_string("123456789012345678901234567890/1"),
            Rational(mpz_class("123456789012345678901234567890")));
}

TEST(Rational, RejectsNonRationalText) {
  for (const char* bad : {"", "1.5", "1/0", "a/b", "1/", "/2", " 1", "nan", "inf", "1e3", "--1"})
    EXPECT_FALSE(parse_rational_string(bad).has_value()) << bad;
}

TEST(Rational, DoubleRoundTripIsExact) {
  for (double v : {0.1, -1e-300, 1e300, 1.0 / 3.0, 5e-324, 123456.789}) {
    const Rational q = rational_from_double(v);
    double back = 0;
    ASSERT_TRUE(exact_double(q, &back));
    EXPECT_EQ(back, v);
    EXPECT_EQ(std::strtod(double_to_string(v).c_str(), nullptr), v);
  }
  EXPECT_FALSE(exact_double(Rational(1, 3)));
  Rational half(-2, 4);
  half.canonicalize();
  EXPECT_EQ(rational_to_string(half), "-1/2");
}

// nearest_double: q = d + f * (next(d) - d) for a double d and a fraction f of
// its ulp gap must round to d for f < 1/2, to next(d) for f > 1/2, and to the
// one with the even significand for f = 1/2 (IEEE 754 round-to-nearest-even).
TEST(Rational, NearestDoubleRoundsToNearestTiesToEven) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-1074, 1023);
  auto even = [](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return (bits & 1u) == 0;
  };
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    double d = std::ldexp(mant(rng), expo(rng) % 1024);
    if (i % 5 == 0) d = std::ldexp(double(i % 3 + 1), -1074 + i % 60);  // subnormal range
    if (!std::isfinite(d) || d == 0) continue;
    const double nx = std::nextafter(d, d > 0 ? INFINITY : -INFINITY);
    if (!std::isfinite(nx)) continue;
    const Rational qd = rational_from_double(d), gap = rational_from_double(nx) - qd;
    for (const Rational f : {Rational(1, 3), Rational(2, 3), Rational(1, 2), Rational(0), Rational(999, 1000),
                             Rational(1, 1000000007)}) {
      const Rational q = qd + f * gap;
      const double want = f < Rational(1, 2) ? d : (f > Rational(1, 2) ? nx : (even(d) ? d : nx));
      ASSERT_EQ(nearest_double(q), want) << "d=" << d << " f=" << f.get_str();
      ++checked;
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(Rational, NearestDoubleAtTheEdgesOfTheRange) {
  EXPECT_EQ(nearest_double(Rational(0)), 0.0);
  EXPECT_EQ(nearest_double(Rational(1, 3)), 1.0 / 3.0);
  EXPECT_EQ(nearest_double(Rational(-2, 3)), -2.0 / 3.0);
  EXPECT_EQ(nearest_double(Rational(1, 10)), 0.1);
  const Rational tiny = rational_from_double(std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(nearest_double(tiny / 2), 0.0);  // tie between 0 (even) and 2^-1074
  EXPECT_EQ(nearest_double(tiny * Rational(3, 4)), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(nearest_double(-tiny * Rational(3, 2)), -2 * std::numeric_limits<double>::denorm_min());  // tie -> even
  const Rational big = rational_from_double(std::numeric_limits<double>::max());
  EXPECT_EQ(nearest_double(big), std::numeric_limits<double>::max());
  const Rational half_ulp = rational_from_double(std::ldexp(1.0, 970));  // half the top ulp 2^971
  EXPECT_EQ(nearest_double(big + half_ulp / 2), std::numeric_limits<double>::max());
  EXPECT_EQ(nearest_double(big + half_ulp), INFINITY);  // tie rounds to even: 2^1024 overflows
  EXPECT_EQ(nearest_double(-big * 4), -INFINITY);
}

TEST(Rational, NearestDoubleTellsWhetherItWasExact) {
  bool exact = false;
  EXPECT_EQ(nearest_double(Rational(3, 4), &exact), 0.75);
  EXPECT_TRUE(exact);
  EXPECT_EQ(nearest_double(Rational(1, 3), &exact), 1.0 / 3.0);
  EXPECT_FALSE(exact);
  EXPECT_EQ(nearest_double(Rational(0), &exact), 0.0);
  EXPECT_TRUE(exact);
}

TEST(Rational, NearestDoubleOfUnreducedFractions) {
  // nearest_double(num, den) without a gcd: the same double as of the
  // reduced rational, signs on either part, common factors of any size.
  std::mt19937_64 rng(3);
  for (int round = 0; round < 20000; ++round) {
    mpz_class n = 0, d = 0, f = 1;
    for (int i = 0, bits = 1 + int(rng() % 150); i < bits; ++i) n = 2 * n + int(rng() & 1);
    for (int i = 0, bits = 1 + int(rng() % 150); i < bits; ++i) d = 2 * d + int(rng() & 1);
    for (int i = 0, bits = int(rng() % 80); i < bits; ++i) f = 2 * f + int(rng() & 1);
    if (d == 0) d = 1;
    if (rng() & 1) n = -n;
    if (rng() & 1) d = -d;
    Rational q(n, d);
    q.canonicalize();
    ASSERT_EQ(nearest_double(mpz_class(n * f), mpz_class(d * f)), nearest_double(q));
  }
  EXPECT_EQ(nearest_double(mpz_class(0), mpz_class(-7)), 0.0);
  EXPECT_EQ(nearest_double(mpz_class(6), mpz_class(-4)), -1.5);
}

TEST(RationalBezier, IntegralHomogeneousFormBisectsAsTheRationalOne) {
  // The pipeline's division-free form: bisection and the unit-end-weight
  // form give the same reduced rationals as HomogeneousCurve's, at every
  // depth, for weights and points with unrelated denominators.
  std::mt19937_64 rng(9);
  for (int round = 0; round < 200; ++round) {
    InputCurve c;
    const int n = 1 + int(rng() % 4);
    for (int i = 0; i <= n; ++i) {
      c.poles.push_back({Rational(long(rng() % 2001) - 1000, 1 + long(rng() % 97)),
                         Rational(long(rng() % 2001) - 1000, 1 + long(rng() % 89))});
      c.weights.push_back(Rational(1 + long(rng() % 1000), 1 + long(rng() % 113)));
    }
    for (auto& p : c.poles) p.x.canonicalize(), p.y.canonicalize();
    for (auto& w : c.weights) w.canonicalize();
    HomogeneousCurve h = homogeneous(c);
    IntegralHomogeneousCurve g = integral(h);
    for (int depth = 0; depth < 8; ++depth) {
      const RationalPoly<Rational> a = unit_end_weight_form(h), b = unit_end_weight_form(g);
      ASSERT_EQ(a.p, b.p);
      ASSERT_EQ(a.w, b.w);
      const UnitEndWeightFractions f = unit_end_weight_fractions(g);
      for (std::size_t k = 0; k < a.p.size(); ++k) ASSERT_EQ(nearest_double(f.px[k], f.pw[k]), nearest_double(a.p[k].x));
      const bool left = rng() & 1;
      auto [hl, hr] = bisect(h);
      auto [gl, gr] = bisect(g);
      h = left ? hl : hr;
      g = left ? gl : gr;
    }
  }
}

namespace bguard {
namespace {
// The definition of simplest_between() as first written (the recursion on
// reduced rationals), the reference for the integer continued fraction.
Rational simplest_between_reference(const Rational& lo, const Rational& hi) {
  if (lo < 0 && hi > 0) return Rational(0);
  if (hi <= 0) return Rational(-simplest_between_reference(Rational(-hi), Rational(-lo)));
  mpz_class fl;
  mpz_fdiv_q(fl.get_mpz_t(), lo.get_num_mpz_t(), lo.get_den_mpz_t());
  const Rational next(fl + 1);
  if (next < hi) return next;
  const Rational a = lo - Rational(fl), b = hi - Rational(fl);
  if (a == 0) {
    const Rational inv = 1 / b;
    mpz_class y;
    mpz_fdiv_q(y.get_mpz_t(), inv.get_num_mpz_t(), inv.get_den_mpz_t());
    return Rational(fl) + Rational(1) / Rational(y + 1);
  }
  return Rational(fl) + 1 / simplest_between_reference(Rational(1 / b), Rational(1 / a));
}

// Brute force for small denominators: the smallest denominator with an
// integer numerator strictly inside, the numerator of least magnitude.
Rational simplest_by_search(const Rational& lo, const Rational& hi) {
  for (long q = 1;; ++q) {
    mpz_class n;
    mpz_fdiv_q(n.get_mpz_t(), mpz_class(lo.get_num() * q).get_mpz_t(), lo.get_den_mpz_t());
    std::vector<Rational> inside;
    for (mpz_class k = n; Rational(k, q) <= hi + 1; ++k)
      if (Rational(k, q) > lo && Rational(k, q) < hi) inside.push_back(Rational(k) / q);
    if (!inside.empty())
      return *std::min_element(inside.begin(), inside.end(),
                               [](const Rational& a, const Rational& b) { return abs(a) < abs(b); });
  }
}
}  // namespace

TEST(Rational, SimplestBetweenIsTheReferenceRecursionAndTheSearch) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Rational> vals{Rational(0), Rational(1), Rational(-1), Rational(1, 3), Rational(-2, 7), Rational(5, 2),
                             Rational(7, 5), Rational(22, 7), Rational(355, 113)};
  for (int i = 0; i < 60; ++i) vals.push_back(rational_from_double(u(rng)));
  for (int i = 0; i < 30; ++i) vals.push_back(rational_from_double(u(rng) * 1e-12 + 0.5));  // close pairs
  for (int i = 0; i < 20; ++i) vals.push_back(Rational(long(rng() % 2000) - 1000, long(rng() % 97) + 1));
  std::size_t checked = 0, searched = 0;
  for (const Rational& x : vals)
    for (const Rational& y : vals) {
      if (!(x < y)) continue;
      const Rational got = simplest_between(x, y);
      ASSERT_EQ(got, simplest_between_reference(x, y)) << x << " .. " << y;
      ASSERT_TRUE(x < got && got < y);
      mpz_class g;
      mpz_gcd(g.get_mpz_t(), got.get_num_mpz_t(), got.get_den_mpz_t());
      ASSERT_EQ(g, 1);  // canonical: the convergents are coprime
      ASSERT_GT(got.get_den(), 0);
      if (y - x > Rational(1, 50) && x.get_den() < 200 && y.get_den() < 200) {
        ASSERT_EQ(got, simplest_by_search(x, y)) << x << " .. " << y;
        ++searched;
      }
      ++checked;
    }
  EXPECT_GT(checked, 6000u);
  EXPECT_GT(searched, 50u);
}
}  // namespace bguard
