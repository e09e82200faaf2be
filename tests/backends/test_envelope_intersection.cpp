// Exact envelope conflict test of step (2) (BG Sec. 3.4), on every backend.
#include "backends/envelope_intersection.hpp"
#include "tests/backends/backend_types.hpp"

namespace bguard::test {
namespace {

template <class B>
class EnvelopeTest : public ::testing::Test {};
TYPED_TEST_SUITE(EnvelopeTest, AllBackends, BackendName);

/// A diamond envelope [p0, bottom, pn, top] around the segment p0 -> pn.
template <class B>
Envelope<typename B::FT> diamond(Rational x0, Rational y0, Rational x1, Rational y1, Rational h) {
  const Rational mx = (x0 + x1) / 2, my = (y0 + y1) / 2, dx = x1 - x0, dy = y1 - y0;
  return {P<B>(x0, y0), P<B>(mx + h * dy, my - h * dx), P<B>(x1, y1), P<B>(mx - h * dy, my + h * dx)};
}

TYPED_TEST(EnvelopeTest, DisjointOverlappingAndTouching) {
  using B = TypeParam;
  const auto a = diamond<B>(0, 0, 2, 0, Rational(1, 4));
  EXPECT_FALSE(envelopes_conflict<B>(a, diamond<B>(3, 0, 5, 0, Rational(1, 4))));
  EXPECT_TRUE(envelopes_conflict<B>(a, diamond<B>(1, -1, 1, 1, Rational(1, 4))));  // crossing
  // Touching at a point that is not a shared curve endpoint is a conflict (closed sets).
  EXPECT_TRUE(envelopes_conflict<B>(a, diamond<B>(1, Rational(1, 2), 1, 2, Rational(1, 4))));
  // Containment.
  EXPECT_TRUE(envelopes_conflict<B>(a, diamond<B>(Rational(1, 2), 0, Rational(3, 2), 0, Rational(1, 10))));
}

TYPED_TEST(EnvelopeTest, SharedEndpointIsAllowedOnlyWithDisjointCones) {
  using B = TypeParam;
  const auto a = diamond<B>(0, 0, 2, 0, Rational(1, 4));
  // Continuing straight on: cones at (2,0) point in opposite directions.
  EXPECT_FALSE(envelopes_conflict<B>(a, diamond<B>(2, 0, 4, 0, Rational(1, 4))));
  // A 90 degree corner: cones of half-angle ~26.6 degrees are disjoint.
  EXPECT_FALSE(envelopes_conflict<B>(a, diamond<B>(2, 0, 2, 2, Rational(1, 4))));
  // A sharp corner: the cones overlap.
  EXPECT_TRUE(envelopes_conflict<B>(a, diamond<B>(2, 0, 0, Rational(1, 2), Rational(1, 4))));
  // Two shared endpoints (a lens): the chord lies in both.
  EXPECT_TRUE(envelopes_conflict<B>(a, diamond<B>(2, 0, 0, 0, Rational(1, 8))));
}

}  // namespace
}  // namespace bguard::test

namespace bguard::test {
namespace {

template <class B>
EnvelopeIntervals intervals(const Envelope<typename B::FT>& e) {
  EnvelopeIntervals iv;
  iv.v.resize(4);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto x = B::to_interval(e[k].x), y = B::to_interval(e[k].y);
    iv.v[k] = {x.first, x.second, y.first, y.second};
  }
  return iv;
}

TYPED_TEST(EnvelopeTest, IntervalFilterOnlyEverProvesSeparation) {
  using B = TypeParam;
  const auto a = diamond<B>(0, 0, 2, 0, Rational(1, 4));
  const auto far = diamond<B>(3, 0, 5, 0, Rational(1, 4));
  EXPECT_TRUE(certainly_separated(intervals<B>(a), intervals<B>(far)));
  // Whenever the filter says "separated", the exact test must agree; conflicts,
  // touching and shared endpoints are never claimed separated.
  for (const auto& b : {diamond<B>(1, -1, 1, 1, Rational(1, 4)), diamond<B>(1, Rational(1, 2), 1, 2, Rational(1, 4)),
                        diamond<B>(2, 0, 4, 0, Rational(1, 4)), diamond<B>(2, 0, 0, Rational(1, 2), Rational(1, 4)),
                        diamond<B>(Rational(1, 2), 0, Rational(3, 2), 0, Rational(1, 10))})
    EXPECT_FALSE(certainly_separated(intervals<B>(a), intervals<B>(b)));
  // Separated by a gap of one part in 10^12: still proven (doubles have room).
  const auto near = diamond<B>(Rational(2000000000001, 1000000000000), 0, 4, 0, Rational(1, 4));
  EXPECT_FALSE(envelopes_conflict<B>(a, near));
  EXPECT_TRUE(certainly_separated(intervals<B>(a), intervals<B>(near)));
}

}  // namespace
}  // namespace bguard::test
