// The exact backend's fast paths compute the same numbers as the reference
// formulas they replace (docs/design.md, "Exact speed"): small-integer
// combinations with shared gcds and the straight elements' points. Random
// and degenerate inputs (zeros, shared denominators) against plain rational
// arithmetic.
#include <gtest/gtest.h>

#include <random>

#include "backends/exact_backend.hpp"
#include "backends/exact_combination.hpp"
#include "backends/straight_element.hpp"

namespace bguard::test {
namespace {

using Q = Rational;
using V = Vec2<Q>;
using B = ExactBackend;

Q random_rational(std::mt19937_64& rng, int bits) {
  std::uniform_int_distribution<int> b(1, bits);
  mpz_class num = 0, den = 0;
  const int nb = b(rng), db = b(rng);
  for (int i = 0; i < nb; ++i) num = 2 * num + int(rng() & 1);
  for (int i = 0; i < db; ++i) den = 2 * den + int(rng() & 1);
  if (den == 0) den = 1;
  if (rng() & 1) num = -num;
  Q q(num, den);
  q.canonicalize();
  return q;
}

TEST(RationalCombination, EqualsPlainArithmetic) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 3000; ++round) {
    // Terms sharing big factors in their denominators (as the net's points do), zeros, negatives.
    const Q shared = random_rational(rng, 200);
    Q x[3];
    for (Q& v : x) {
      switch (rng() % 5) {
        case 0: v = 0; break;
        case 1: v = random_rational(rng, 300); break;
        case 2: v = random_rational(rng, 100) * shared; break;
        case 3: v = random_rational(rng, 100) / (shared == 0 ? Q(3) : shared); break;
        default: v = Q(int(rng() % 17) - 8, 1 + int(rng() % 12)); break;
      }
      v.canonicalize();
    }
    const int terms = 1 + int(rng() % 3);
    const RationalCombination comb(&x[0], terms > 1 ? &x[1] : nullptr, terms > 2 ? &x[2] : nullptr);
    // Batches: the same values as one by one (shared and separate gcds).
    {
      const unsigned long div = 1 + rng() % RationalCombination::kMaxCoefficient;
      std::vector<std::array<unsigned long, 3>> cs(1 + rng() % 20);
      for (auto& c : cs)
        for (int i = 0; i < terms; ++i) c[std::size_t(i)] = rng() % (rng() % 8 == 0 ? 40 : 6);
      std::vector<Q> got(cs.size());
      comb.many(cs.data(), cs.size(), div, got.data());
      for (std::size_t v = 0; v < cs.size(); ++v) {
        Q expect = 0;
        for (int i = 0; i < terms; ++i) expect += Q(mpz_class(cs[v][std::size_t(i)])) * x[i];
        expect /= Q(mpz_class(div));
        ASSERT_EQ(got[v], expect);
        Q canon = got[v];
        canon.canonicalize();
        ASSERT_EQ(got[v].get_num(), canon.get_num());
        ASSERT_EQ(got[v].get_den(), canon.get_den());
      }
    }
    for (int k = 0; k < 8; ++k) {
      std::array<unsigned long, 3> c{0, 0, 0};
      const unsigned long limit = (rng() % 4 == 0) ? 100 : RationalCombination::kMaxCoefficient + 1;
      for (int i = 0; i < terms; ++i) c[std::size_t(i)] = rng() % limit;
      const unsigned long div = 1 + rng() % ((rng() % 4 == 0) ? 60 : RationalCombination::kMaxCoefficient);
      Q expect = 0;
      for (int i = 0; i < terms; ++i) expect += Q(mpz_class(c[std::size_t(i)])) * x[i];
      expect /= Q(mpz_class(div));
      const Q got = comb(c, div);
      ASSERT_EQ(got, expect);
      // Canonical, so that every later operation and the output text are the same.
      Q canon = got;
      canon.canonicalize();
      ASSERT_EQ(got.get_num(), canon.get_num()) << x[0] << " " << x[1] << " " << x[2] << " c " << c[0] << " " << c[1] << " " << c[2] << " k " << div;
      ASSERT_EQ(got.get_den(), canon.get_den());
    }
  }
}

TEST(StraightElementExact, EqualsTheStepwiseSums) {
  std::mt19937_64 rng(3);
  for (int round = 0; round < 500; ++round) {
    Q shared = random_rational(rng, 150);
    if (shared == 0) shared = 3;
    auto pt = [&]() {
      return rng() % 2 ? V{random_rational(rng, 200), random_rational(rng, 200)}
                       : V{random_rational(rng, 80) / shared, random_rational(rng, 80) * shared};
    };
    const V a = pt(), b = pt(), c = rng() % 5 ? pt() : a;
    for (int n = 1; n <= 6; ++n) {
      // The formulas these replace: a + t (b - a) / n, and a + i (b - a) / n + j (c - a) / n.
      const auto edge = linear_edge<B>(a, b, n);
      V step = (b - a) / Q(n), cur = a;
      ASSERT_EQ(edge.size(), std::size_t(n + 1));
      for (int t = 1; t < n; ++t) {
        cur += step;
        ASSERT_EQ(edge[std::size_t(t)], cur);
      }
      ASSERT_EQ(edge.back(), b);
      std::vector<V> net(triangle_point_count(n));
      straight_element_interior<B>(a, b, c, n, net.data());
      const V u = (b - a) / Q(n), v = (c - a) / Q(n);
      for (int i = 1; i < n; ++i)
        for (int j = 1; i + j < n; ++j) ASSERT_EQ(net[bernstein_index(n, n - i - j, i)], a + Q(i) * u + Q(j) * v);
    }
  }
}

}  // namespace
}  // namespace bguard::test
