// Every construction on every backend (typed tests over (construction,
// backend) pairs): the RBG figure instances (RBG Figs. 7-10) and the
// polynomial fixtures, each output certified by the independent exact
// verifier (exact conformance for the exact backend, rounded for doubles).
#include <nlohmann/json.hpp>

#include <fstream>

#include "backends/construction_rbg.hpp"
#include "backends/pipeline.hpp"
#include "core/curve_io.hpp"
#include "datasets_gen/named.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

template <class B, ConstructionId C>
struct Variant_ {
  using Backend = B;
  static constexpr ConstructionId construction = C;
};

using AllVariants = ::testing::Types<Variant_<ExactBackend, ConstructionId::bg>, Variant_<FloatBackend, ConstructionId::bg>,
                                     Variant_<ExactBackend, ConstructionId::rbg>, Variant_<FloatBackend, ConstructionId::rbg>>;
struct VariantName {
  template <class T>
  static std::string GetName(int) {
    std::string s = std::string(to_string(T::construction)) + "_" + T::Backend::name;
    for (char& ch : s)
      if (ch == '-') ch = '_';
    return s;
  }
};

template <class T>
class ConstructionTest : public ::testing::Test {};
TYPED_TEST_SUITE(ConstructionTest, AllVariants, VariantName);

const std::string kFixtures = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/";

/// The verifier's verdict on a pipeline result (the oracle).
template <class FT>
verify::VerifyReport certify(const PipelineResult<FT>& r, const CurveSet& set) {
  verify::VerifyOptions vo;
  vo.quality = false;
  if (!std::is_same_v<FT, Rational>) vo.conformance = verify::ConformanceMode::rounded;
  return verify::verify_mesh(exact_copy(r.mesh), set, vo);
}

bool any_rational(const CurveSet& set) {
  for (const auto& c : set.curves)
    if (!c.is_polynomial()) return true;
  return false;
}

TYPED_TEST(ConstructionTest, RbgFiguresAreCertifiedOrRefusedByBg) {
  using B = typename TypeParam::Backend;
  for (const char* fig : {"rbg-fig7", "rbg-fig8", "rbg-fig9-spiral", "rbg-fig10"}) {
    for (const auto& inst : gen::named_instances(fig)) {
      SCOPED_TRACE(inst.name);
      PipelineOptions opt;
      opt.construction = TypeParam::construction;
      const auto r = run_pipeline<B>(inst.set, opt);
      if (TypeParam::construction == ConstructionId::bg && any_rational(inst.set)) {
        // BG is polynomial: an honest input failure that names the curve.
        EXPECT_FALSE(r.ok);
        EXPECT_EQ(r.failed_step, Step::input);
        EXPECT_NE(r.reason.find("rational curve"), std::string::npos) << r.reason;
        continue;
      }
      ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
      EXPECT_EQ(r.construction, TypeParam::construction);
      // Rational meshes are one order higher (unit-end-weight form) and carry weights.
      EXPECT_EQ(r.mesh.degree, int(inst.set.max_degree()) + (any_rational(inst.set) ? 1 : 0));
      EXPECT_EQ(r.mesh.weights.empty(), !any_rational(inst.set));
      const auto rep = certify(r, inst.set);
      EXPECT_TRUE(rep.certified()) << rep.summary();
      EXPECT_EQ(rep.regular, r.mesh.triangles.size());
    }
  }
}

TYPED_TEST(ConstructionTest, CircleAndEllipseNeedMoreBisectionsForLargerMu) {
  using B = typename TypeParam::Backend;
  if (TypeParam::construction == ConstructionId::bg) GTEST_SKIP() << "rational input";
  const auto inst = gen::named_instances("rbg-fig8").front();
  std::size_t bis[2];
  for (int k = 0; k < 2; ++k) {
    PipelineOptions opt;
    opt.construction = TypeParam::construction;
    opt.mu = k == 0 ? Rational(1, 100) : Rational(1, 10);
    const auto r = run_pipeline<B>(inst.set, opt);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.domain, DomainMode::closed);
    EXPECT_TRUE(certify(r, inst.set).certified());
    bis[k] = r.stats.count("step2", "bisections");
  }
  // RBG Fig. 8: a larger mu gives taller elements that need more bisections.
  EXPECT_EQ(bis[0], 2u);
  EXPECT_EQ(bis[1], 4u);
}

TYPED_TEST(ConstructionTest, EveryOPointOfFig7IsCertified) {
  using B = typename TypeParam::Backend;
  if (TypeParam::construction == ConstructionId::bg) GTEST_SKIP() << "o is an RBG parameter";
  for (const auto& inst : gen::named_instances("rbg-fig7"))
    for (OPoint o : {OPoint::midpoint, OPoint::p0, OPoint::below_w, OPoint::below_half_w}) {
      SCOPED_TRACE(inst.name + " o=" + to_string(o));
      PipelineOptions opt;
      opt.construction = TypeParam::construction;
      opt.o_point = o;
      const auto r = run_pipeline<B>(inst.set, opt);
      ASSERT_TRUE(r.ok) << r.reason;
      EXPECT_TRUE(certify(r, inst.set).certified());
    }
}

TYPED_TEST(ConstructionTest, PolynomialFixturesAreCertified) {
  using B = typename TypeParam::Backend;
  std::ifstream in(kFixtures + "expected.json");
  const nlohmann::json expected = nlohmann::json::parse(in);  // a named value: the loop must not range over a temporary
  std::size_t checked = 0;
  for (const auto& fx : expected["fixtures"]) {
    const std::string name = fx["name"].get<std::string>();
    if (fx[B::name]["outcome"] == "failure" || name == "spiral") continue;  // spiral: kept short
    // Open bug (issue 9 notes): rbg does not finish fig3_cubic (exact) and
    // exhausts step 2's depth budget on fig3_quadratic; bg meshes both.
    if (TypeParam::construction == ConstructionId::rbg && name.rfind("fig3_", 0) == 0) continue;
    ++checked;
    SCOPED_TRACE(name);
    const CurveSet set = read_curves(kFixtures + fx["file"].get<std::string>());
    PipelineOptions opt;
    opt.construction = TypeParam::construction;
    const auto r = run_pipeline<B>(set, opt);
    ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
    EXPECT_EQ(r.mesh.degree, int(set.max_degree()));  // polynomial input: no order raise
    EXPECT_TRUE(r.mesh.weights.empty());
    // Exact conformance for exact meshes, rounded for doubles: certified
    // wherever bg's mesh of the fixture is (tests/fixtures/expected.json).
    const auto rep = certify(r, set);
    const bool want = std::is_same_v<B, ExactBackend> ? fx[B::name]["certified"].template get<bool>()
                                                      : fx[B::name].value("certified_rounded", false);
    EXPECT_EQ(rep.certified(), want) << rep.summary();
    EXPECT_TRUE(rep.check("regularity")->passed() && rep.check("continuity")->passed()) << rep.summary();
  }
  // Every fixture bg meshes on this backend (9 exact, 6 float), less the two fig3 ones for rbg.
  const std::size_t all = std::is_same_v<B, ExactBackend> ? 9u : 6u;
  EXPECT_EQ(checked, TypeParam::construction == ConstructionId::rbg ? all - 2 : all);
}

TYPED_TEST(ConstructionTest, SelfCheckHoldsOnEveryExactNet) {
  // The exact construction satisfies its own certificate by the paper's
  // proof (BG Prop. 3.9 / RBG Theorem 1); --self-check always must not fail.
  using B = typename TypeParam::Backend;
  if (!std::is_same_v<B, ExactBackend>) GTEST_SKIP() << "float nets are self-checked by default";
  for (const char* fig : {"rbg-fig8", "rbg-fig10"}) {
    const auto inst = gen::named_instances(fig).front();
    if (TypeParam::construction == ConstructionId::bg) continue;
    PipelineOptions opt;
    opt.construction = TypeParam::construction;
    opt.self_check = SelfCheck::always;
    const auto r = run_pipeline<B>(inst.set, opt);
    EXPECT_TRUE(r.ok) << fig << ": " << r.reason;
  }
}

}  // namespace
}  // namespace bguard::test
