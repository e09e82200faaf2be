// The float backend's certified constructions (issue 11,
// backends/float_fallback.hpp, backends/element_fallback.hpp): reproducers
// that failed in doubles where the exact backend meshes, on every
// construction and backend, each output certified by the independent
// verifier (rounded conformance for doubles); and translation / scaling
// invariance: moved and scaled inputs give the same success and element
// counts on float as on exact.
#include <cmath>

#include "backends/pipeline.hpp"
#include "datasets_gen/named.hpp"
#include "tests/backends/backend_types.hpp"
#include "tests/backends/pipeline_oracle.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

template <class T>
class FloatCertifiedTest : public ::testing::Test {};
TYPED_TEST_SUITE(FloatCertifiedTest, AllVariants, VariantName);

using V = Vec2<Rational>;
using D = std::pair<double, double>;

CurveSet curves(const std::vector<std::vector<D>>& polys, DomainMode mode = DomainMode::auto_detect) {
  CurveSet set;
  set.domain = mode;
  for (const auto& poly : polys) {
    InputCurve c;
    c.id = std::to_string(set.curves.size());
    for (const auto& [x, y] : poly) c.poles.push_back({rational_from_double(x), rational_from_double(y)});
    set.curves.push_back(std::move(c));
  }
  return set;
}

// A straight segment written as a cubic whose third points were rounded to
// doubles (a + (b - a) / 3 in doubles): its control vectors are parallel to
// 2^-42 (the rounded cross product is 0.0: step (1) divided by it).
const std::vector<D> kElevatedLine{{-1.0481414916324345, 0.17691690118380743},
                                   {-0.8721541056908507, 0.2565046522507976},
                                   {-0.6961667197492669, 0.3360924033177878},
                                   {-0.520179333807683, 0.4156801543847779}};
// Closed with two more such segments: a triangle (closed domain, one-sided envelopes).
const std::vector<std::vector<D>> kElevatedLoop{
    kElevatedLine,
    {{-0.520179333807683, 0.4156801543847779}, {-0.1791591503943833, -0.3021747514237306},
     {0.1618610330189164, -1.0200296572322392}, {0.5028812164322161, -1.7378845630407476}},
    {{0.5028812164322161, -1.7378845630407476}, {-0.014126352922667507, -1.0996174082992294},
     {-0.5311339222775511, -0.461350253557711}, {-1.0481414916324345, 0.17691690118380743}}};
// The same kind of segment at coordinates of 1e-21, crossing both axes.
const std::vector<D> kTinyCrossing{{-5.7857955713112115e-21, -4.003318907013338e-21},
                                   {-1.494684369532605e-21, -5.174882712603726e-22},
                                   {2.7964268322460017e-21, 2.9683423644925925e-21},
                                   {7.087538034024609e-21, 6.4541730002455584e-21}};

/// Every pole scaled by s and moved by (dx, dy), rounded to the nearest
/// double (a file of moved coordinates: both backends mesh the same
/// doubles), or kept exact with `exact` (the float backend rounds them).
CurveSet moved(const CurveSet& in, const Rational& dx, const Rational& dy, const Rational& s = 1,
               bool exact = false) {
  CurveSet out = in;
  for (auto& c : out.curves)
    for (auto& p : c.poles) {
      p = {s * p.x + dx, s * p.y + dy};
      if (!exact) p = convert<Rational>(convert<double>(p));
    }
  return out;
}

/// The larger side of the poles' bounding box.
Rational extent(const CurveSet& set) {
  Rational lo_x = set.curves[0].poles[0].x, hi_x = lo_x, lo_y = set.curves[0].poles[0].y, hi_y = lo_y;
  for (const auto& c : set.curves)
    for (const auto& p : c.poles) {
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
      lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    }
  return std::max(hi_x - lo_x, hi_y - lo_y);
}

/// A smooth curve of degree n: poles (i/n, 0.3 sin(7i/n)) in doubles.
CurveSet smooth(int n) {
  std::vector<D> p;
  for (int i = 0; i <= n; ++i) p.push_back({double(i) / n, 0.3 * std::sin(7.0 * i / n)});
  return curves({p});
}

template <class T>
PipelineResult<typename T::Backend::MeshFT> run(const CurveSet& set) {
  PipelineOptions opt;
  opt.construction = T::construction;
  return run_pipeline<typename T::Backend>(set, opt);
}


/// A named stage counter summed over the stages.
std::size_t total(const PipelineStats& s, const char* counter) {
  std::size_t n = 0;
  for (const auto& st : s.stages) n += st.get(counter);
  return n;
}

TYPED_TEST(FloatCertifiedTest, RoundedStraightCubicsAloneInALoopAndShiftedAreCertified) {
  using B = typename TypeParam::Backend;
  const std::vector<std::pair<std::string, CurveSet>> inputs{
      {"line", curves({kElevatedLine})},
      {"loop", curves(kElevatedLoop)},
      {"tiny crossing", curves({kTinyCrossing})},
      {"line + (0, -317)", moved(curves({kElevatedLine}), 0, -317)},
      {"line + (1000, 0)", moved(curves({kElevatedLine}), 1000, 0)},
      {"loop + (1000, -317)", moved(curves(kElevatedLoop), 1000, -317)},
      {"loop + (1/3, 0) exactly", moved(curves(kElevatedLoop), Rational(1, 3), 0, 1, true)},
      {"tiny crossing + (0, 1e-20)", moved(curves({kTinyCrossing}), 0, rational_from_double(1e-20))},
      {"tiny crossing + (-3e-18, 1e-19)", moved(curves({kTinyCrossing}), rational_from_double(-3e-18),
                                                rational_from_double(1e-19))}};
  for (const auto& [name, set] : inputs) {
    SCOPED_TRACE(name);
    const auto r = run<TypeParam>(set);
    ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
    const auto rep = certify(r, set);
    EXPECT_TRUE(rep.certified()) << rep.summary();
    EXPECT_EQ(rep.regular, r.mesh.triangles.size());
  }
  if constexpr (std::is_same_v<B, FloatBackend>) {
    if (TypeParam::construction == ConstructionId::bg) {
      // The cause named in the issue, measured: the guards of the rounded
      // straight cubic needed the exact intersection (the rounded divisor is 0.0).
      const auto r = run<TypeParam>(curves({kElevatedLine}));
      EXPECT_EQ(r.stats.count("step1", "exact_intersections"), 2u);
      const auto e = run_pipeline<ExactBackend>(curves({kElevatedLine}), PipelineOptions{});
      EXPECT_EQ(r.stats.curved_elements, e.stats.curved_elements);
      EXPECT_EQ(r.stats.straight_elements, e.stats.straight_elements);
    }
  }
}

TYPED_TEST(FloatCertifiedTest, SmoothHighDegreeCurveMeshes) {
  using B = typename TypeParam::Backend;
  if (TypeParam::construction == ConstructionId::rbg_visibility)
    GTEST_SKIP() << "rbg-visibility needs more than 2 minutes for degree 80 on both backends (not a float issue)";
  const CurveSet set = smooth(80);
  const auto r = run<TypeParam>(set);
  ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
  EXPECT_EQ(r.mesh.degree, 80);
  // The pipeline's own check (the Prop. 3.9 / Theorem 1 premise on every
  // net, exact predicates) certifies regularity unless det J had to; the
  // verifier certifies the bg meshes (10 s each at degree 80).
  if (TypeParam::construction == ConstructionId::bg) {
    const auto rep = certify(r, set);
    EXPECT_TRUE(rep.certified()) << rep.summary();
    if constexpr (std::is_same_v<B, FloatBackend>) {
      // The paper's second row halves its gaps: q_78 is 2^-78 of the row
      // from q_79, below an ulp; the net is rebuilt exactly with the gaps spread.
      EXPECT_EQ(r.stats.count("step4", "exact_nets"), 1u);
      EXPECT_EQ(r.stats.count("step4", "det_certified_nets"), 0u);
      EXPECT_EQ(r.stats.count("step5", "exact_nets"), 0u);
    }
  }
  if constexpr (std::is_same_v<B, FloatBackend>) {
    if (TypeParam::construction == ConstructionId::bg) {
      const auto r160 = run<TypeParam>(smooth(160));
      ASSERT_TRUE(r160.ok) << step_name(r160.failed_step) << ": " << r160.reason;
      EXPECT_EQ(total(r160.stats, "det_certified_nets"), 0u);  // every net passed the premise
      EXPECT_EQ(r160.stats.curved_elements, 2u);
    }
  }
}

// BG Fig. 19's 1e-30 degree corner on every construction and backend. On
// float the plain step (3) leaves straight triangles from the corner to the
// rectangle that are thinner than an ulp at their far end: step (5) builds
// each exactly from its doubles, rounds, and certifies it irregular. Steps
// (3)-(5) then run again with step (3) refined around those triangles
// (issue 11); the curved elements are the exact backend's.
TYPED_TEST(FloatCertifiedTest, Fig19CornerIsMeshedAndCertified) {
  using B = typename TypeParam::Backend;
  const auto inst = gen::named_instances("bg-fig19").front();
  const auto r = run<TypeParam>(inst.set);
  ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
  EXPECT_EQ(r.stats.curved_elements, 408u);  // 2 x 204 guarded pieces (expected.json)
  EXPECT_TRUE(certify(r, inst.set).certified());
  if constexpr (std::is_same_v<B, FloatBackend>) {
    EXPECT_EQ(r.stats.count("step3", "refinement_retries"), 1u);  // the refinement around the failed triangles sufficed
    EXPECT_GT(r.stats.count("step5", "failed_straight_before_retry"), 0u);
    EXPECT_GT(r.stats.count("step3", "steiner_points"), 0u);
  } else {
    EXPECT_EQ(r.stats.count("step3", "refinement_retries"), 0u);  // exact: never retried
  }
}

// The step-5 retry runs only after a step-5 failure: not on an input whose
// plain run succeeds (its counters stay 0). A requested refinement (--step3
// cdt) is never retried (retry_with_refinement()); no input is known on which
// the requested refinement still fails step 5 in doubles (tried: the Fig. 19
// corner at 1e-30 .. 1e-100 degrees, scaled 1e-3 .. 1e6, cdt angles 0.01 .. 20.7),
// so what is checked here is that the requested refinement alone meshes the
// Fig. 19 corner on float, whose plain step 3 fails step 5 (test above).
TEST(FloatStep5Retry, OnlyAfterAFailureAndARequestedRefinementMeshesFig19Alone) {
  const auto inst = gen::named_instances("bg-fig3").front();
  PipelineOptions opt;
  const auto r = run_pipeline<FloatBackend>(inst.set, opt);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.stats.count("step3", "refinement_retries"), 0u);
  EXPECT_EQ(r.stats.count("step5", "failed_straight_before_retry"), 0u);
  opt.step3 = *parse_step3("cdt");
  const auto fig19 = gen::named_instances("bg-fig19").front();
  const auto c = run_pipeline<FloatBackend>(fig19.set, opt);
  ASSERT_TRUE(c.ok) << c.reason;
  EXPECT_EQ(c.stats.count("step3", "refinement_retries"), 0u);
  EXPECT_EQ(c.stats.count("step5", "failed_straight_before_retry"), 0u);
  EXPECT_GT(c.stats.count("step3", "steiner_points"), 0u);
  EXPECT_TRUE(certify(c, fig19.set).certified());
}

// Translation and scaling invariance of the outcome: the same input moved
// by offsets of several magnitudes (up to 2^20 times its size, across 0
// too) and scaled by powers of two, written as doubles, meshes on float
// exactly when it meshes on exact, with the same element counts.
TEST(FloatInvariance, MovedAndScaledInputsGiveTheSameOutcomeAndCountsOnBothBackends) {
  std::vector<std::pair<std::string, CurveSet>> bases{{"line", curves({kElevatedLine})},
                                                      {"loop", curves(kElevatedLoop)},
                                                      {"tiny crossing", curves({kTinyCrossing})}};
  for (const char* fig : {"bg-fig3", "bg-fig17"})
    for (const auto& inst : gen::named_instances(fig)) bases.push_back({inst.name, inst.set});
  // Offsets in units of the input's size: (0, -317), (1000, 0), (-1/2, -1/2)
  // (the usual inputs straddle 0 then), (1/3, -2/7), 2^20 (1, -1), 2^-30.
  const std::vector<std::pair<Rational, Rational>> offsets{
      {0, 0}, {0, -317}, {1000, 0}, {Rational(-1, 2), Rational(-1, 2)}, {Rational(1, 3), Rational(-2, 7)},
      {1048576, -1048576}, {Rational(1, 1 << 30), 0}};
  const std::vector<Rational> scales{1, Rational(1, 1 << 20), 1024, Rational(1, 8)};
  int compared = 0;
  for (const auto& [name, base] : bases) {
    const Rational size = extent(base);
    for (const auto& [ux, uy] : offsets)
      for (const Rational& s : scales) {
        if (s != 1 && (ux != 0 || uy != 0) && ux != 1000) continue;  // scales with and without one offset
        const Rational dx = ux * size * s, dy = uy * size * s;
        const CurveSet set = moved(base, dx, dy, s);
        SCOPED_TRACE(name + " scaled " + rational_to_string(s) + " moved (" + rational_to_string(dx) + ", " +
                     rational_to_string(dy) + ")");
        for (ConstructionId c : {ConstructionId::bg, ConstructionId::rbg}) {
          PipelineOptions opt;
          opt.construction = c;
          // The exact run with the paper's formulas for the free choices: the
          // float backend's construction (the short axis and guards change
          // which pieces step (2) bisects; test_fixtures.cpp does the same).
          PipelineOptions paper = opt;
          paper.short_choices = false;
          const auto e = run_pipeline<ExactBackend>(set, paper);
          const auto f = run_pipeline<FloatBackend>(set, opt);
          ASSERT_TRUE(e.ok) << to_string(c) << " exact " << step_name(e.failed_step) << ": " << e.reason;
          EXPECT_TRUE(f.ok) << to_string(c) << " float " << step_name(f.failed_step) << ": " << f.reason;
          if (!f.ok) continue;
          EXPECT_EQ(f.stats.curved_elements, e.stats.curved_elements) << to_string(c);
          EXPECT_EQ(f.stats.straight_elements, e.stats.straight_elements) << to_string(c);
          ++compared;
        }
      }
  }
  EXPECT_GE(compared, 100);
}

}  // namespace
}  // namespace bguard::test
