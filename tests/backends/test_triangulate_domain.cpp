// Step (3): constrained triangulation with holes (BG Sec. 3.4), on every backend.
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

}  // namespace
}  // namespace bguard::test
