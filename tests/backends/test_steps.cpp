// Steps (1) and (2) of BG Sec. 3.4 in isolation, on every backend.
#include "backends/bisect_until_guardable.hpp"
#include "backends/construction_bg.hpp"
#include "backends/resolve_envelope_conflicts.hpp"
#include "tests/backends/backend_types.hpp"

namespace bguard::test {
namespace {

template <class B>
class StepTest : public ::testing::Test {};
TYPED_TEST_SUITE(StepTest, AllBackends, BackendName);

template <class B>
Piece<B> root(Poly<typename B::FT> c, std::size_t curve = 0) {
  Piece<B> p;
  p.curve = curve;
  p.c = std::move(c);
  return p;
}

TYPED_TEST(StepTest, Step1SplitsALoopIntoContiguousGuardablePieces) {
  using B = TypeParam;
  const Piece<B> loop = root<B>(poly<B>({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}}));
  std::vector<Piece<B>> out;
  std::size_t bisections = 0;
  ASSERT_EQ((bisect_until_guardable<B, BgConstruction<B>>(loop, ConstructionContext<B>{}, PipelineOptions{}, out, bisections)), "");
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(bisections, out.size() - 1);  // a binary tree with out.size() leaves
  EXPECT_EQ(out.front().s0, Rational(0));
  EXPECT_EQ(out.back().s1, Rational(1));
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_TRUE(curve_axis<B>(out[i].c)) << "piece " << i << " is guardable";
    if (i == 0) continue;
    EXPECT_EQ(out[i].s0, out[i - 1].s1);              // contiguous in parameter
    EXPECT_EQ(out[i].c.front(), out[i - 1].c.back());  // and share the split point exactly
  }
  // Exactly on the curve: the exact backend's pieces are the restrictions.
  if constexpr (std::is_same_v<B, ExactBackend>)
    for (const auto& p : out)
      EXPECT_EQ(convert_poly<Rational>(p.c), restrict_to(convert_poly<Rational>(loop.c), p.s0, p.s1));
}

TYPED_TEST(StepTest, Step1ReportsTheBudget) {
  using B = TypeParam;
  PipelineOptions opt;
  opt.max_depth = 1;
  std::vector<Piece<B>> out;
  std::size_t bisections = 0;
  const std::string err = bisect_until_guardable<B, BgConstruction<B>>(
      root<B>(poly<B>({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 1}, {3, 1}, {3, 3}})), ConstructionContext<B>{}, opt, out, bisections);
  EXPECT_NE(err.find("max_depth"), std::string::npos) << err;
}

TYPED_TEST(StepTest, Step2LeavesNoConflictingPairAndTilesEachCurve) {
  using B = TypeParam;
  using FT = typename B::FT;
  const FT mu = B::from_rational(Rational(1, 100));
  // A long flat curve and a short bump close above it: their envelopes overlap.
  std::vector<Piece<B>> pieces = {root<B>(poly<B>({{0, 0}, {3, 1}, {6, -1}, {9, 0}}), 0),
                                  root<B>(poly<B>({{4, Rational(1, 2)}, {Rational(17, 4), 2}, {Rational(19, 4), 2}, {5, Rational(1, 2)}}), 1)};
  for (auto& p : pieces) {
    p.w_hat = B::norm(p.c.front() - p.c.back());
    ASSERT_TRUE(make_guarded(p, mu));
  }
  ASSERT_TRUE(envelopes_conflict<B>(pieces[0].envelope, pieces[1].envelope));
  StageStats stage;
  int depth = 0;
  ConstructionContext<B> ctx;
  ctx.mu = mu;
  ASSERT_EQ((resolve_envelope_conflicts<B, BgConstruction<B>>(pieces, ctx, PipelineOptions{}, stage, depth)), "");
  EXPECT_GT(stage.get("bisections"), 0u);
  EXPECT_EQ(pieces.size(), 2 + stage.get("bisections"));
  for (std::size_t i = 0; i < pieces.size(); ++i)
    for (std::size_t j = i + 1; j < pieces.size(); ++j)
      EXPECT_FALSE(envelopes_conflict<B>(pieces[i].envelope, pieces[j].envelope)) << i << " vs " << j;
  // Pieces come back sorted by (curve, parameter) and tile each curve.
  Rational next[2] = {0, 0};
  for (const auto& p : pieces) {
    EXPECT_EQ(p.s0, next[p.curve]);
    next[p.curve] = p.s1;
  }
  EXPECT_EQ(next[0], Rational(1));
  EXPECT_EQ(next[1], Rational(1));
}

}  // namespace
}  // namespace bguard::test
