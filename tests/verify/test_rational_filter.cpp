// The filters of the rational det J certificate (jacobian_bound.hpp): double
// intervals on the translated homogeneous net, then integers at 128 / 512 bits
// with an a-priori error bound, then the exact coefficients. Every verdict a
// filter gives must be the exact path's (filter off), and its lower bound must
// not exceed the exact minimum coefficient. At mesh level: a generated RBG
// mesh keeps its verdict, and known-bad versions of it are still rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>
#include <sys/wait.h>
#include <unistd.h>

#include "core/curve_io.hpp"
#include "core/mesh_io.hpp"
#include "test_util.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::verify;

namespace {

/// A rational element of degree n: the affine positions of a reference
/// triangle perturbed by up to amp / (16 n), mapped by (x, y) -> (o + s x,
/// o + s sy y); weights 1 at the corners and 1 + d / 2^60 (d up to 2^59, so
/// in (1/2, 3/2)) elsewhere: long numbers, as in unit-end-weight forms.
Mesh<Rational> random_rational_element(int n, int amp, std::mt19937_64& rng, const Rational& ox = 0,
                                       const Rational& oy = 0, const Rational& s = 1, const Rational& sy = 1) {
  std::uniform_int_distribution<int> d(-amp, amp);
  std::uniform_int_distribution<long> dw(-(1L << 59), 1L << 59);
  Mesh<Rational> m;
  m.degree = n;
  m.triangles = {{0, 1, 2}};
  const Rational two60 = Rational(mpz_class(1) << 60);
  for (int i = n; i >= 0; --i)
    for (int j = n - i; j >= 0; --j) {
      const int k = n - i - j;
      const Rational x = Rational(2 * j + k, 2 * n) + Rational(d(rng), 16 * n);
      const Rational y = Rational(k, n) + Rational(d(rng), 16 * n);
      m.control_points.push_back({ox + s * x, oy + s * sy * y});
      const bool corner = i == n || j == n || k == n;
      m.weights.push_back(corner ? Rational(1) : Rational(1) + Rational(dw(rng)) / two60 / 3);
    }
  m.vertices = {m.control_points[bernstein_index(n, n, 0)], m.control_points[bernstein_index(n, 0, n)],
                m.control_points[bernstein_index(n, 0, 0)]};
  return m;
}

JacobianBoundOptions exact_only() {
  JacobianBoundOptions o;
  o.use_filter = false;
  return o;
}

Rational min_coefficient(const Mesh<Rational>& m, std::size_t t) {
  const auto c = det_coefficients(m, t);
  return *std::min_element(c.begin(), c.end());
}

/// The filtered certificate of element t against the exact one: same status;
/// a filter's lower bound is <= the exact minimum coefficient. Returns the stats.
JacobianStats agree_with_exact(const Mesh<Rational>& m, std::size_t t) {
  JacobianStats st;
  const ElementBound b = jacobian_bound(m, t, {}, &st);
  const ElementBound e = jacobian_bound(m, t, exact_only());
  EXPECT_EQ(b.status, e.status) << "triangle " << t;
  if (st.exact_fallbacks == 0) {
    EXPECT_LE(Rational(b.lower_bound), min_coefficient(m, t)) << "triangle " << t;
  }
  return st;
}

}  // namespace

TEST(RationalFilter, RandomElementsAgreeWithTheExactPath) {
  std::mt19937_64 rng(20250101);
  std::size_t regular = 0, irregular = 0, by_double = 0, exact = 0;
  for (int n : {1, 2, 3, 4, 5, 8})
    for (int trial = 0; trial < (n <= 5 ? 18 : 3); ++trial) {
      const int amp = trial % 3 == 0 ? 1 : (trial % 3 == 1 ? 4 : 24);
      const Mesh<Rational> m = random_rational_element(n, amp, rng);
      SCOPED_TRACE("degree " + std::to_string(n) + " trial " + std::to_string(trial));
      const JacobianStats st = agree_with_exact(m, 0);
      by_double += st.filter_certified;
      exact += st.exact_fallbacks;
      const ElementStatus s = jacobian_bound(m, 0).status;
      regular += s == ElementStatus::certified_regular;
      irregular += s == ElementStatus::certified_irregular;
    }
  EXPECT_GT(regular, 20u);
  EXPECT_GT(irregular, 5u);
  EXPECT_GT(by_double, 30u);
  std::printf("rational filter: %zu regular, %zu irregular; %zu by the double filter, %zu exact fallbacks\n", regular,
              irregular, by_double, exact);
}

// Far below one ulp (shrunk by 2^-100 at (1/3, 2/3), thin ones squashed by
// 2^-60 more): doubles see a point; the fixed-point stage decides.
TEST(RationalFilter, FixedPointStageDecidesTinyAndThinElements) {
  std::mt19937_64 rng(77);
  std::size_t by_fixed_point = 0, irregular = 0;
  for (int n = 2; n <= 4; ++n)
    for (int trial = 0; trial < 12; ++trial) {
      const int amp = trial % 3 == 0 ? 1 : (trial % 3 == 1 ? 4 : 24);
      const Rational tiny = Rational(1) / Rational(mpz_class(1) << 100);
      const Rational squash = trial % 2 ? Rational(1) / Rational(mpz_class(1) << 60) : Rational(1);
      const Mesh<Rational> m = random_rational_element(n, amp, rng, Rational(1, 3), Rational(2, 3), tiny, squash);
      SCOPED_TRACE("degree " + std::to_string(n) + " trial " + std::to_string(trial));
      const JacobianStats st = agree_with_exact(m, 0);
      EXPECT_EQ(st.filter_certified, 0u);
      by_fixed_point += st.fixed_point_certified;
      irregular += jacobian_bound(m, 0, exact_only()).status == ElementStatus::certified_irregular;
    }
  EXPECT_GT(by_fixed_point, 20u);
  EXPECT_GT(irregular, 3u);
}

// A corner coefficient exactly 0 (the two control points next to corner a
// collinear with it): no filter can certify its sign either way, the exact
// path rejects the element. A zero a hair away from it (2^-300) is decided.
TEST(RationalFilter, ExactlyDegenerateCornerIsRejectedByTheExactPath) {
  std::mt19937_64 rng(5);
  Mesh<Rational> m = random_rational_element(3, 1, rng);
  const int n = 3;
  ASSERT_EQ(jacobian_bound(m, 0).status, ElementStatus::certified_regular);
  const Vec2<Rational> a = m.control_point(0, n, 0), b1 = m.control_point(0, n - 1, 1);
  Vec2<Rational>& c1 = m.control_points[bernstein_index(n, n - 1, 0)];
  c1 = a + Rational(1, 2) * (b1 - a);  // on the segment a -> b1: cross = 0
  JacobianStats st;
  const ElementBound b = jacobian_bound(m, 0, {}, &st);
  EXPECT_EQ(b.status, ElementStatus::certified_irregular);
  EXPECT_EQ(st.exact_fallbacks, 1u);
  EXPECT_LE(b.lower_bound, 0);
  // Pushed 2^-300 to the left of a -> b1 (the side of the regular element): positive again.
  const Vec2<Rational> d = b1 - a;
  const Rational eps = Rational(1) / Rational(mpz_class(1) << 300);
  for (const int side : {+1, -1}) {
    Mesh<Rational> p = m;
    p.control_points[bernstein_index(n, n - 1, 0)] = c1 + Rational(side) * eps * Vec2<Rational>(Rational(-d.y), d.x);
    SCOPED_TRACE(side);
    const JacobianStats s2 = agree_with_exact(p, 0);
    EXPECT_EQ(s2.exact_fallbacks, 0u);
  }
}

// --- a generated RBG mesh ----------------------------------------------------

namespace {

int run(const std::string& args) {
  const std::string cmd = std::string(BGUARD_BINARY) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct Generated {
  Mesh<Rational> mesh;
  CurveSet curves;
};

/// Rational dataset A, 4 curves (about 90 degree-4 rational elements), meshed
/// by rbg/exact: every number a long rational.
const Generated& generated() {
  static const Generated g = [] {
    const auto dir = std::filesystem::temp_directory_path() / ("bguard_rational_filter_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string data = (dir / "data").string(), mesh = (dir / "mesh.json").string();
    EXPECT_EQ(run("gen A --count 1 --seed 3 --rational --curves 4 --jobs 1 --quiet --out " + data), 0);
    EXPECT_EQ(run("mesh " + data + "/A_0000.json --backend exact --construction rbg -o " + mesh), 0);
    Generated r;
    r.mesh = read_mesh(mesh);
    r.curves = read_curves(data + "/A_0000.json");
    std::filesystem::remove_all(dir);
    return r;
  }();
  return g;
}

/// Elements to compare with the exact path (about 67 ms each): the ones with
/// the smallest filter lower bounds relative to their largest coefficient
/// enclosure, plus every 16th.
std::vector<std::size_t> sample(const Mesh<Rational>& m, const VerifyReport& r, std::size_t worst) {
  std::vector<std::size_t> idx(m.triangles.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return r.elements[a].lower_bound < r.elements[b].lower_bound;
  });
  std::vector<std::size_t> s(idx.begin(), idx.begin() + std::min(worst, idx.size()));
  for (std::size_t t = 0; t < m.triangles.size(); t += 16) s.push_back(t);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

}  // namespace

TEST(RationalMesh, GeneratedRbgMeshKeepsItsVerdict) {
  const Generated& g = generated();
  ASSERT_FALSE(g.mesh.weights.empty());
  ASSERT_GE(g.mesh.triangles.size(), 30u);
  const VerifyReport r = verify_mesh(g.mesh, g.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_EQ(r.jacobian.exact_fallbacks, 0u) << r.summary();
  EXPECT_EQ(r.jacobian.filter_certified + r.jacobian.fixed_point_certified, g.mesh.triangles.size());
  for (std::size_t t : sample(g.mesh, r, 4)) {
    SCOPED_TRACE("triangle " + std::to_string(t));
    const ElementBound e = jacobian_bound(g.mesh, t, exact_only());
    EXPECT_EQ(e.status, ElementStatus::certified_regular);
    EXPECT_LE(Rational(r.elements[t].lower_bound), min_coefficient(g.mesh, t));
  }
}

TEST(RationalMesh, BadVersionsOfTheGeneratedMeshAreRejected) {
  const Generated& g = generated();
  const int n = g.mesh.degree;
  ASSERT_EQ(n, 4);
  const std::size_t per = g.mesh.points_per_triangle();
  // A curved element (an element with a non-unit weight).
  std::size_t curved = 0;
  while (curved < g.mesh.triangles.size() &&
         std::all_of(g.mesh.weights.begin() + curved * per, g.mesh.weights.begin() + (curved + 1) * per,
                     [](const Rational& w) { return w == 1; }))
    ++curved;
  ASSERT_LT(curved, g.mesh.triangles.size());
  const std::size_t interior = bernstein_index(n, 2, 1);  // (2, 1, 1)
  const Vec2<Rational> a = g.mesh.control_point(curved, n, 0), b = g.mesh.control_point(curved, 0, n),
                       c = g.mesh.control_point(curved, 0, 0);

  {  // (1) Inverted: corners b and c swapped (with the net): every corner negative.
    Mesh<Rational> m = g.mesh;
    std::vector<Vec2<Rational>> pts(m.control_points.begin() + curved * per, m.control_points.begin() + (curved + 1) * per);
    std::vector<Rational> ws(m.weights.begin() + curved * per, m.weights.begin() + (curved + 1) * per);
    for (int i = n; i >= 0; --i)
      for (int j = n - i; j >= 0; --j) {
        m.control_points[curved * per + bernstein_index(n, i, j)] = pts[bernstein_index(n, i, n - i - j)];
        m.weights[curved * per + bernstein_index(n, i, j)] = ws[bernstein_index(n, i, n - i - j)];
      }
    std::swap(m.triangles[curved][1], m.triangles[curved][2]);
    const VerifyReport r = verify_mesh(m, g.curves);
    EXPECT_FALSE(r.certified());
    EXPECT_TRUE(r.has("regularity", "irregular_element")) << r.summary();
    EXPECT_EQ(r.elements[curved].status, ElementStatus::certified_irregular);
    EXPECT_EQ(jacobian_bound(m, curved, exact_only()).status, ElementStatus::certified_irregular);
  }
  {  // (2) Folded: the interior point (2,1,1) dragged far across edge b->c; corners stay positive.
    Mesh<Rational> m = g.mesh;
    m.control_points[curved * per + interior] = a + Rational(6) * ((b + c) / Rational(2) - a);
    const VerifyReport r = verify_mesh(m, g.curves);
    EXPECT_FALSE(r.certified());
    EXPECT_TRUE(r.has("regularity", "irregular_element")) << r.summary();
    EXPECT_EQ(r.elements[curved].status, ElementStatus::certified_irregular);
    EXPECT_EQ(r.irregular, 1u);
    EXPECT_LT(r.elements[curved].lower_bound, 0);
  }
  {  // (3) A weight of a curve edge one part in 2^200 off: not on the curve.
    Mesh<Rational> m = g.mesh;
    const CurveEdge& ce = m.curve_edges.front();
    const std::size_t t = std::size_t(ce.triangle);
    const std::size_t slot = t * per + (ce.edge == 0 ? bernstein_index(n, n - 2, 2)
                                         : ce.edge == 1 ? bernstein_index(n, 0, n - 2) : bernstein_index(n, 2, 0));
    m.weights[slot] *= Rational(1) + Rational(1) / Rational(mpz_class(1) << 200);
    const VerifyReport r = verify_mesh(m, g.curves);
    EXPECT_FALSE(r.certified());
    EXPECT_TRUE(r.has("conformance", "edge_not_on_curve")) << r.summary();
    EXPECT_TRUE(r.check("regularity")->passed()) << r.summary();  // still a regular element
  }
  {  // (4) A zero weight.
    Mesh<Rational> m = g.mesh;
    m.weights[curved * per + interior] = 0;
    const VerifyReport r = verify_mesh(m, g.curves);
    EXPECT_FALSE(r.certified());
    EXPECT_TRUE(r.has("regularity", "nonpositive_weight")) << r.summary();
  }
}
