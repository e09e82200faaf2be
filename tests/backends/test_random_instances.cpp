// Randomised instances of four kinds (isolated curves of degree 1-6, closed
// C0 loops with corners, grid networks with valence-4 branch points, and
// stacks of near-parallel S-curves with narrow gaps), each proven valid by
// the exact Sec. 3.1 checks, meshed on every backend and certified by the
// independent verifier. This is how the 1-norm axis defect of curve_axis()
// was found; it keeps unusual cone angles and narrow passages covered.
#include <random>

#include "backends/pipeline.hpp"
#include "core/input_checks.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

/// A canonical p/q (GMP's comparisons assume canonical fractions).
Rational Q(long p, long q) {
  Rational r(p, q);
  r.canonicalize();
  return r;
}

/// Coordinates on a 1/256 grid (exact doubles), from a fixed-seed engine.
struct Gen {
  std::mt19937_64 rng;
  explicit Gen(std::uint64_t seed) : rng(seed) {}
  Rational grid(double lo, double hi) {
    const long a = long(std::ceil(lo * 256)), b = long(std::floor(hi * 256));
    return Q(std::uniform_int_distribution<long>(a, b)(rng), 256);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
};

InputCurve curve(std::vector<Vec2<Rational>> poles) {
  InputCurve c;
  c.poles = std::move(poles);
  return c;
}

CurveSet random_instance(int kind, std::uint64_t seed) {
  Gen g(seed);
  CurveSet set;
  set.source = "random-" + std::to_string(kind) + "-" + std::to_string(seed);
  using V = Vec2<Rational>;
  if (kind == 0) {  // isolated curves in grid cells
    const int k = g.integer(2, 4), deg = g.integer(1, 6);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        std::vector<V> p;
        for (int t = 0; t <= deg; ++t) p.push_back({Rational(3 * i) + g.grid(0.2, 2.8), Rational(3 * j) + g.grid(0.2, 2.8)});
        set.curves.push_back(curve(p));
      }
  } else if (kind == 1) {  // a closed C0 loop with corners (a star polygon with bulging edges)
    const int m = g.integer(3, 9), deg = g.integer(1, 4);
    std::vector<V> corner;
    for (int i = 0; i < m; ++i) {
      // Directions on a rational parametrisation of the circle, radius on the grid.
      const Rational t = Q(2 * i + 1 - m, m + 1), r = g.grid(1, 3);
      corner.push_back({r * (1 - t * t) / (1 + t * t), r * 2 * t / (1 + t * t)});
    }
    for (int i = 0; i < m; ++i) {
      const V a = corner[i], b = corner[(i + 1) % m];
      std::vector<V> p{a};
      for (int t = 1; t < deg; ++t) {
        const Rational s = Q(t, deg), off = g.grid(-0.3, 0.3);
        p.push_back({a.x + s * (b.x - a.x) - off * (b.y - a.y), a.y + s * (b.y - a.y) + off * (b.x - a.x)});
      }
      p.push_back(b);
      set.curves.push_back(curve(p));
    }
  } else if (kind == 2) {  // a grid network: valence-4 branch points
    const int k = g.integer(2, 4);
    for (int j = 0; j <= k; ++j)
      for (int i = 0; i < k; ++i) {
        const Rational a = g.grid(-0.3, 0.3);
        set.curves.push_back(curve({{Rational(i), Rational(j)}, {Q(3 * i + 1, 3), j + a},
                                    {Q(3 * i + 2, 3), j - a}, {Rational(i + 1), Rational(j)}}));
      }
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j < k; ++j) {
        const Rational a = g.grid(-0.3, 0.3);
        set.curves.push_back(curve({{Rational(i), Rational(j)}, {i + a, Q(3 * j + 1, 3)},
                                    {i - a, Q(3 * j + 2, 3)}, {Rational(i), Rational(j + 1)}}));
      }
  } else {  // stacked S-curves with narrow gaps
    const int m = g.integer(2, 6);
    const Rational gap = Q(1, 16 << g.integer(0, 6));
    for (int r = 0; r < m; ++r) {
      const Rational y = r * gap;
      set.curves.push_back(curve({{0, y}, {1, y + 1}, {2, y - 1}, {3, y}}));
    }
  }
  return set;
}

template <class B>
class RandomInstanceTest : public ::testing::Test {};
TYPED_TEST_SUITE(RandomInstanceTest, AllBackends, BackendName);

TYPED_TEST(RandomInstanceTest, ValidInstancesMeshAndCertify) {
  using B = TypeParam;
  int meshed = 0;
  for (int kind = 0; kind < 4; ++kind)
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const CurveSet set = random_instance(kind, seed);
      SCOPED_TRACE(set.source);
      if (!check_input_assumptions(set).ok()) continue;  // the generator may draw crossings
      const auto r = run_pipeline<B>(set, PipelineOptions{});
      if (std::is_same_v<B, ExactBackend>) ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
      if (!r.ok) {  // float: an honest failure of a numerical step, never of the input
        EXPECT_NE(r.failed_step, Step::input) << r.reason;
        continue;
      }
      ++meshed;
      const auto rep = verify::verify_mesh(exact_copy(r.mesh), set);
      EXPECT_TRUE(rep.check("regularity")->passed()) << rep.summary();
      EXPECT_TRUE(rep.check("continuity")->passed()) << rep.summary();
      if (std::is_same_v<B, ExactBackend>) EXPECT_TRUE(rep.certified()) << rep.summary();
    }
  EXPECT_GE(meshed, 30);
}

}  // namespace
}  // namespace bguard::test
