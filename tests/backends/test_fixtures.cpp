// The regression fixtures of the core pipeline (BG Figs. 3/18, 15, 16, 17, 19
// and the authors' input form), run on every backend. Each fixture carries
// its expected properties in tests/fixtures/expected.json; every output is
// checked by the independent exact verifier (verify/), the oracle.
#include <nlohmann/json.hpp>

#include <fstream>

#include "backends/pipeline.hpp"
#include "core/curve_io.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

const std::string kFixtures = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/";

nlohmann::json expected_fixtures() {
  std::ifstream in(kFixtures + "expected.json");
  return nlohmann::json::parse(in)["fixtures"];
}

template <class B>
class FixtureTest : public ::testing::Test {};
TYPED_TEST_SUITE(FixtureTest, AllBackends, BackendName);

TYPED_TEST(FixtureTest, ExpectedCountsAndCertifiedByTheVerifier) {
  using B = TypeParam;
  for (const auto& fx : expected_fixtures()) {
    SCOPED_TRACE(fx["name"].get<std::string>());
    const CurveSet set = read_curves(kFixtures + fx["file"].get<std::string>());
    const auto r = run_pipeline<B>(set, PipelineOptions{});
    const nlohmann::json& ex = fx[B::name];
    if (ex["outcome"] == "failure") {
      // The honest failure row: the step that failed, with a reason.
      EXPECT_FALSE(r.ok);
      EXPECT_EQ(int(r.failed_step), ex["failed_step"].get<int>()) << r.reason;
      EXPECT_FALSE(r.reason.empty());
      if (ex.contains("reason_contains"))
        EXPECT_NE(r.reason.find(ex["reason_contains"].get<std::string>()), std::string::npos) << r.reason;
      continue;
    }
    ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
    EXPECT_EQ(to_string(r.domain), fx["domain"].get<std::string>());
    EXPECT_EQ(r.stats.curved_elements, ex["curved"].get<std::size_t>());
    EXPECT_EQ(r.stats.straight_elements, ex["straight"].get<std::size_t>());
    EXPECT_EQ(r.stats.count("step1", "bisections"), ex["bisections_step1"].get<std::size_t>());
    EXPECT_EQ(r.stats.count("step2", "bisections"), ex["bisections_step2"].get<std::size_t>());
    // Structural identities of the construction.
    EXPECT_EQ(r.mesh.triangles.size(), r.stats.curved_elements + r.stats.straight_elements);
    EXPECT_EQ(r.mesh.curve_edges.size(), r.stats.curved_elements);
    if (r.domain == DomainMode::bbox) EXPECT_EQ(r.stats.curved_elements, 2 * r.stats.pieces);

    const verify::VerifyReport rep = verify::verify_mesh(exact_copy(r.mesh), set);
    EXPECT_TRUE(rep.check("regularity")->passed()) << rep.summary();
    EXPECT_TRUE(rep.check("continuity")->passed()) << rep.summary();
    EXPECT_EQ(rep.regular, r.mesh.triangles.size());
    EXPECT_EQ(rep.check("conformance")->passed(), ex["conforming"].get<bool>()) << rep.summary();
    EXPECT_EQ(rep.certified(), ex["certified"].get<bool>()) << rep.summary();
    if (!rep.check("conformance")->passed())
      for (const auto& f : rep.check("conformance")->findings)
        EXPECT_TRUE(f.code == "edge_not_on_curve" || f.code == "coverage") << f.code << ": " << f.message;
    // A mesh in doubles is certified in rounded mode: every curve edge is the
    // nearest doubles of the input restriction (float_backend.hpp).
    if (ex.contains("certified_rounded")) {
      verify::VerifyOptions vo;
      vo.conformance = verify::ConformanceMode::rounded;
      vo.quality = false;
      const verify::VerifyReport rr = verify::verify_mesh(exact_copy(r.mesh), set, vo);
      EXPECT_EQ(rr.certified(), ex["certified_rounded"].get<bool>()) << rr.summary();
    }
  }
}

// Differential test: the float backend runs the same construction as the
// exact one and differs only by rounding. On every fixture where both succeed
// they bisect identically, build the same guarding triangles (same corner
// ids, curves and parameters), and every float control point of a curve edge
// lies within rounding of the exact one. (Guards may differ by more: for a
// straight curve x is the midpoint, but the float copy of an elevated line is
// not exactly straight and x is then an ill-conditioned intersection; and the
// Delaunay triangulation of slightly different points may flip diagonals.)
TEST(FixtureDifferential, FloatMatchesExactUpToRounding) {
  for (const auto& fx : expected_fixtures()) {
    if (fx["float"]["outcome"] != "success") continue;
    SCOPED_TRACE(fx["name"].get<std::string>());
    const CurveSet set = read_curves(kFixtures + fx["file"].get<std::string>());
    // The paper's formulas for the free choices: the float backend's
    // construction (short choices are compared below, ShortChoicesDifferential).
    PipelineOptions paper;
    paper.short_choices = false;
    const auto e = run_pipeline<ExactBackend>(set, paper);
    const auto f = run_pipeline<FloatBackend>(set, PipelineOptions{});
    ASSERT_TRUE(e.ok && f.ok);
    ASSERT_EQ(e.stats.pieces, f.stats.pieces);
    ASSERT_EQ(e.mesh.curve_edges.size(), f.mesh.curve_edges.size());
    const std::size_t curved = e.stats.curved_elements, per = e.mesh.points_per_triangle();
    for (std::size_t t = 0; t < curved; ++t) ASSERT_EQ(e.mesh.triangles[t], f.mesh.triangles[t]);
    for (std::size_t i = 0; i < e.mesh.curve_edges.size(); ++i) {
      EXPECT_EQ(e.mesh.curve_edges[i].t0, f.mesh.curve_edges[i].t0);
      EXPECT_EQ(e.mesh.curve_edges[i].t1, f.mesh.curve_edges[i].t1);
    }
    double scale = 0, worst = 0;
    for (const auto& v : e.mesh.vertices) scale = std::max({scale, std::fabs(v.x.get_d()), std::fabs(v.y.get_d())});
    const int n = e.mesh.degree;
    for (std::size_t t = 0; t < curved; ++t)
      for (int k = 0; k <= n; ++k) {
        const std::size_t i = t * per + bernstein_index(n, n - k, k);
        const auto& a = e.mesh.control_points[i];
        const auto& b = f.mesh.control_points[i];
        worst = std::max({worst, std::fabs(a.x.get_d() - b.x), std::fabs(a.y.get_d() - b.y)});
      }
    EXPECT_LE(worst, 1e-9 * scale) << "largest float-exact difference " << worst << " at scale " << scale;
  }
}

// Construction vs construction (issue 10): the exact backend's short free
// choices against the paper's formulas, on every fixture both mesh. The
// short guards lie inside the paper's guarding triangles (piece.hpp,
// short_guard()); on these fixtures step (2) needs no more bisections (not
// a theorem: which piece is bisected depends on heights); the written
// numbers are shorter; the verifier certifies the short mesh (also in
// ExpectedCountsAndCertifiedByTheVerifier, which runs the default).
TEST(ShortChoicesDifferential, NoMoreBisectionsAndShorterNumbersThanThePaperFormulas) {
  for (const auto& fx : expected_fixtures()) {
    if (fx["exact"]["outcome"] != "success") continue;
    SCOPED_TRACE(fx["name"].get<std::string>());
    const CurveSet set = read_curves(kFixtures + fx["file"].get<std::string>());
    PipelineOptions paper;
    paper.short_choices = false;
    const auto s = run_pipeline<ExactBackend>(set, PipelineOptions{});
    const auto f = run_pipeline<ExactBackend>(set, paper);
    ASSERT_TRUE(s.ok && f.ok);
    EXPECT_LE(s.stats.count("step2", "bisections"), f.stats.count("step2", "bisections"));
    EXPECT_LE(s.stats.pieces, f.stats.pieces);
    EXPECT_LE(s.stats.numbers.numerator_bits_total + s.stats.numbers.denominator_bits_total,
              f.stats.numbers.numerator_bits_total + f.stats.numbers.denominator_bits_total);
    const verify::VerifyReport rep = verify::verify_mesh(exact_copy(s.mesh), set);
    EXPECT_TRUE(rep.certified()) << rep.summary();
  }
}

}  // namespace
}  // namespace bguard::test
