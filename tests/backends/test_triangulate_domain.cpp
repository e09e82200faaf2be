// Step (3): constrained triangulation with holes (BG Sec. 3.4), on every backend.
#include "backends/flip_double_guard_triangles.hpp"
#include "backends/triangulate_domain.hpp"
#include "tests/backends/backend_types.hpp"

namespace bguard::test {
namespace {

template <class B>
class TriangulateTest : public ::testing::Test {};
TYPED_TEST_SUITE(TriangulateTest, AllBackends, BackendName);

template <class B>
Rational area2(const std::vector<Vec2<typename B::FT>>& pts, const std::array<std::size_t, 3>& f) {
  const auto a = convert<Rational>(pts[f[0]]), b = convert<Rational>(pts[f[1]]), c = convert<Rational>(pts[f[2]]);
  return cross(b - a, c - a);
}

TYPED_TEST(TriangulateTest, SquareWithSquareHoleIsAnAnnulusOfEightTriangles) {
  using B = TypeParam;
  std::vector<Vec2<typename B::FT>> pts = {P<B>(0, 0), P<B>(4, 0), P<B>(4, 4), P<B>(0, 4),
                                           P<B>(1, 1), P<B>(3, 1), P<B>(3, 3), P<B>(1, 3)};
  std::vector<std::pair<std::size_t, std::size_t>> cons = {{0, 1}, {1, 2}, {2, 3}, {3, 0},
                                                           {4, 5}, {5, 6}, {6, 7}, {7, 4}};
  const DomainTriangulation t = triangulate_domain<B>(pts, cons);
  ASSERT_TRUE(t.error.empty()) << t.error;
  EXPECT_EQ(t.faces.size(), 8u);  // annulus with 4 + 4 boundary vertices, no interior vertex
  Rational sum = 0;
  for (const auto& f : t.faces) {
    const Rational a = area2<B>(pts, f);
    EXPECT_GT(a, 0) << "faces are counter-clockwise";
    sum += a;
  }
  EXPECT_EQ(sum, Rational(2 * (16 - 4)));  // exactly the annulus area (doubled)
}

TYPED_TEST(TriangulateTest, NestedHoleInsideHoleIsMeshedAgain) {
  using B = TypeParam;
  // Parity of crossings: outer ring, a hole, and an island inside the hole.
  std::vector<Vec2<typename B::FT>> pts = {P<B>(0, 0), P<B>(6, 0), P<B>(6, 6), P<B>(0, 6), P<B>(1, 1), P<B>(5, 1),
                                           P<B>(5, 5), P<B>(1, 5), P<B>(2, 2), P<B>(4, 2), P<B>(4, 4), P<B>(2, 4)};
  std::vector<std::pair<std::size_t, std::size_t>> cons;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t i = 0; i < 4; ++i) cons.push_back({4 * r + i, 4 * r + (i + 1) % 4});
  const DomainTriangulation t = triangulate_domain<B>(pts, cons);
  ASSERT_TRUE(t.error.empty()) << t.error;
  Rational sum = 0;
  for (const auto& f : t.faces) sum += area2<B>(pts, f);
  EXPECT_EQ(sum, Rational(2 * (36 - 16 + 4)));
}

TYPED_TEST(TriangulateTest, CrossingConstraintsAreReportedNotRepaired) {
  using B = TypeParam;
  std::vector<Vec2<typename B::FT>> pts = {P<B>(0, 0), P<B>(2, 2), P<B>(0, 2), P<B>(2, 0)};
  const DomainTriangulation t = triangulate_domain<B>(pts, {{0, 1}, {2, 3}});
  EXPECT_FALSE(t.error.empty());
}

TYPED_TEST(TriangulateTest, PointOnAConstraintIsReported) {
  using B = TypeParam;
  std::vector<Vec2<typename B::FT>> pts = {P<B>(0, 0), P<B>(2, 0), P<B>(1, 0), P<B>(1, 1)};
  const DomainTriangulation t = triangulate_domain<B>(pts, {{0, 1}});
  EXPECT_FALSE(t.error.empty());
}

// Step (3): a triangle touching two guarding triangles is fixed by a flip
// where its neighbour touches none, the quadrilateral is strictly convex and
// the flip is no worse shaped than the split (flip_double_guard_triangles.hpp).
// T = (u, w, v) with guard edges w -> v and v -> u; its neighbour across
// u -> w is (w, u, z).
template <class B>
std::pair<std::size_t, std::vector<std::array<std::size_t, 3>>> flip_case(const Rational& vx, const Rational& vy,
                                                                          const Rational& zx, const Rational& zy,
                                                                          bool neighbour_touches_guard) {
  const std::vector<Vec2<typename B::FT>> pts = {P<B>(0, 0), P<B>(4, 0), P<B>(vx, vy), P<B>(zx, zy)};
  std::vector<std::array<std::size_t, 3>> faces = {{0, 1, 2}, {1, 0, 3}};
  std::set<std::pair<std::size_t, std::size_t>> guards = {{1, 2}, {0, 2}};
  if (neighbour_touches_guard) guards.insert({0, 3});
  const std::size_t n = flip_double_guard_triangles<B>(faces, pts, guards);
  return {n, faces};
}

TYPED_TEST(TriangulateTest, DoubleGuardTriangleIsFlippedWhereTheNeighbourAllows) {
  using B = TypeParam;
  using F = std::vector<std::array<std::size_t, 3>>;
  // A flat T (its centroid split has a 9.5 degree corner) and a good neighbour: flipped to (u, z, v), (z, w, v).
  auto [n, faces] = flip_case<B>(2, 1, 2, -3, false);
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(faces, (F{{0, 3, 2}, {3, 1, 2}}));
  // Each new triangle has one guard edge, and both are counter-clockwise with the quadrilateral's area.
  const std::vector<Vec2<typename B::FT>> pts = {P<B>(0, 0), P<B>(4, 0), P<B>(2, 1), P<B>(2, -3)};
  EXPECT_EQ(area2<B>(pts, faces[0]) + area2<B>(pts, faces[1]), Rational(4 + 12));
  EXPECT_GT(area2<B>(pts, faces[0]), 0);
  EXPECT_GT(area2<B>(pts, faces[1]), 0);
  // The neighbour touches a guarding triangle itself: kept (T is split later).
  EXPECT_EQ(flip_case<B>(2, 1, 2, -3, true).first, 0u);
  // The quadrilateral is not convex at w: kept.
  auto [n2, f2] = flip_case<B>(2, 1, 6, Rational(-1, 2), false);
  EXPECT_EQ(n2, 0u);
  EXPECT_EQ(f2, (F{{0, 1, 2}, {1, 0, 3}}));
  // Convex, but the flip would make a sliver at w (smallest sine 0.05)
  // where the split's and the neighbour's smallest is 0.22: kept.
  EXPECT_EQ(flip_case<B>(2, Rational(7, 2), Rational(9, 2), -1, false).first, 0u);
}

}  // namespace
}  // namespace bguard::test
