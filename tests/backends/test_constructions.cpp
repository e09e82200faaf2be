// Every construction on every backend (typed tests over (construction,
// backend) pairs): the RBG figure instances (RBG Figs. 7-10) and the
// polynomial fixtures, each output certified by the independent exact
// verifier (exact conformance for the exact backend, rounded for doubles).
#include <nlohmann/json.hpp>

#include <fstream>

#include "backends/construction_rbg.hpp"
#include "tests/backends/piece_fixtures.hpp"
#include "backends/pipeline.hpp"
#include "core/curve_io.hpp"
#include "datasets_gen/named.hpp"
#include "tests/backends/backend_types.hpp"
#include "tests/backends/pipeline_oracle.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

template <class T>
class ConstructionTest : public ::testing::Test {};
TYPED_TEST_SUITE(ConstructionTest, AllVariants, VariantName);

const std::string kFixtures = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/";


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
  // RBG Fig. 8: a larger mu gives taller elements that need more bisections
  // (rbg, rbg-conepair); rbg-visibility's less tall elements (RBG App. A)
  // need none more here.
  EXPECT_EQ(bis[0], 2u);
  EXPECT_EQ(bis[1], TypeParam::construction == ConstructionId::rbg_visibility ? 2u : 4u);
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
  // Every fixture bg meshes on this backend (9 exact, 7 float: corner1e30
  // since the float step-5 retry, issue 11), for every construction.
  EXPECT_EQ(checked, (std::is_same_v<B, ExactBackend> ? 9u : 7u));
}

TYPED_TEST(ConstructionTest, HoleNearARationalArcIsNestedByTheArcItself) {
  // A closed domain bounded by a rational quadratic (weights 1, 10, 1) and
  // two segments, with a triangular hole whose vertex (0.9, 0.9) lies
  // between the arc (midpoint ~(0.9545, 0.9545)) and the polynomial curve on
  // the arc's unit-end-weight control points (midpoint ~(0.857, 0.857)).
  // Nesting decided on that stand-in made the hole a second outer loop and
  // the mesh failed the verifier's partition check (inconsistent_orientation);
  // core/loop_area.hpp's winding number of the arc itself nests it.
  using B = typename TypeParam::Backend;
  if (TypeParam::construction == ConstructionId::bg) GTEST_SKIP() << "bg refuses rational curves";
  const CurveSet set = read_curves(kFixtures + "rational_hole_near_arc.json");
  PipelineOptions opt;
  opt.construction = TypeParam::construction;
  const auto r = run_pipeline<B>(set, opt);
  ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
  EXPECT_EQ(r.domain, DomainMode::closed);
  const auto rep = certify(r, set);
  EXPECT_TRUE(rep.certified()) << rep.summary();
  EXPECT_TRUE(rep.check("partition")->passed()) << rep.summary();
}

TYPED_TEST(ConstructionTest, StatsCountTheSizesOfTheWrittenNumbers) {
  // PipelineStats::numbers: every control point coordinate and weight of the
  // mesh as the exact rational it denotes (doubles: dyadic), recomputed here
  // from the mesh's exact copy with GMP.
  using B = typename TypeParam::Backend;
  const bool rational = TypeParam::construction != ConstructionId::bg;
  const CurveSet set = rational ? gen::named_instances("rbg-fig8").front().set
                                : read_curves(kFixtures + "fig3_cubic.json");
  PipelineOptions opt;
  opt.construction = TypeParam::construction;
  const auto r = run_pipeline<B>(set, opt);
  ASSERT_TRUE(r.ok) << r.reason;
  const Mesh<Rational> e = exact_copy(r.mesh);
  std::size_t count = 0, nt = 0, nm = 0, dt = 0, dm = 0;
  auto add = [&](const Rational& v) {
    const std::size_t nb = sgn(v) == 0 ? 0 : mpz_sizeinbase(v.get_num_mpz_t(), 2), db = mpz_sizeinbase(v.get_den_mpz_t(), 2);
    ++count, nt += nb, dt += db, nm = std::max(nm, nb), dm = std::max(dm, db);
  };
  for (const auto& p : e.control_points) add(p.x), add(p.y);
  for (const auto& w : e.weights) add(w);
  const auto& n = r.stats.numbers;
  EXPECT_EQ(n.count, 2 * e.control_points.size() + e.weights.size());
  EXPECT_EQ(n.count, count);
  EXPECT_EQ(n.numerator_bits_total, nt);
  EXPECT_EQ(n.numerator_bits_max, nm);
  EXPECT_EQ(n.denominator_bits_total, dt);
  EXPECT_EQ(n.denominator_bits_max, dm);
  if (std::is_same_v<B, FloatBackend>) {
    EXPECT_LE(n.numerator_bits_max, 53u);  // coordinates below 2^53: an odd significand times a power of two
  }
}

TYPED_TEST(ConstructionTest, Fig3CornersNeedFewStep2Bisections) {
  // The corners of fig3 where RBG Sec. 3.3's lowest point of the cone
  // region is the curve's endpoint (construction_rbg.hpp, tip_base()): step
  // (2) bisected them to the depth budget (quadratic, 2233 bisections) or
  // for minutes (cubic, exact) while the tip stayed above the endpoint.
  using B = typename TypeParam::Backend;
  if (TypeParam::construction != ConstructionId::rbg) GTEST_SKIP() << "the Sec. 3.3 tip (App. A places its own)";
  for (const auto& [file, bisections, depth] : {std::tuple{"fig3_quadratic.json", 12u, 6}, {"fig3_cubic.json", 1u, 1}}) {
    SCOPED_TRACE(file);
    const CurveSet set = read_curves(kFixtures + file);
    PipelineOptions opt;
    opt.construction = TypeParam::construction;
    const auto r = run_pipeline<B>(set, opt);
    ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
    EXPECT_EQ(r.stats.count("step2", "bisections"), bisections);
    EXPECT_EQ(r.stats.max_depth, depth);
    EXPECT_TRUE(certify(r, set).certified());
  }
}


TEST(RbgTip, EndpointLowestPointStillGivesVanishingInnerAngles) {
  // RBG Lemma 7 on the two fig3 corners whose region R has its lowest point
  // at p_0 at every depth: the quadratic ab turning towards its guarded side
  // (the cone at p_0 contains the other) and the cubic ca with p_0, p_1, p_2
  // collinear (zero curvature at p_0). The tip must still leave p_0 along
  // the chord: tan of the inner angle at p_0, exactly, shrinks by at least a
  // quarter per bisection towards p_0 (it is O(w)). With the tip above p_0
  // the angle stayed just above 90 degrees at every depth (the tip slightly
  // behind p_0 along d: tan -4.25 at depth 0, -4.7e7 at depth 10).
  using B = ExactBackend;
  using Q = ExactBackend::FT;
  ConstructionContext<B> ctx;
  ctx.mu = Q(1, 100);
  const Poly<Q> quadratic{{0, 0}, {Q(18, 5), Q(-3, 10)}, {4, 0}};
  const Poly<Q> cubic{{2, 3}, {Q(3, 2), Q(5, 2)}, {Q(1, 2), Q(3, 2)}, {0, 0}};
  for (const Poly<Q>& c : {quadratic, cubic}) {
    SCOPED_TRACE(c.size() - 1);
    Piece<B> p = left_piece(c);
    std::optional<Q> last;
    for (int k = 0; k <= 10; ++k) {
      const auto f = RbgConstruction<B>::frame(p, 0, ctx);
      ASSERT_TRUE(f);
      // The paper's lowest point of R is p_0 itself (the cause).
      const auto low = rbg::lowest_point(rbg::common_region<B>(*f), f->axis.n);
      ASSERT_TRUE(low);
      EXPECT_EQ(*low, p.c.front());
      ASSERT_TRUE(RbgConstruction<B>::make_guarded(p, ctx));
      const Vec2<Q> chord = p.c.back() - p.c.front(), t = p.tip[0] - p.c.front();
      // Strictly between p_0 and p_n along d: both are strict envelope vertices.
      EXPECT_GT(dot(f->axis.d, t), 0);
      EXPECT_LT(dot(f->axis.d, t), dot(f->axis.d, chord));
      EXPECT_GE(p.envelope.end0, 0);
      EXPECT_GE(p.envelope.end1, 0);
      const Q tan = cross(chord, t) / dot(chord, t);
      EXPECT_GT(tan, 0);
      if (last) {
        EXPECT_LE(tan, *last * Q(3, 4)) << "depth " << k;
      }
      last = tan;
      p = bisect_piece(p).first;
    }
  }
}

TEST(RbgTip, StraightPieceTipIsAboveTheChordMidpoint) {
  // A straight piece: R is the half-plane above the line, every point of it
  // is lowest and the lowest point found is the apex p_0 (an inner angle of
  // 90 degrees under any bisection); the slab of tip_base() is the line
  // through the chord midpoint, as BG's guard of a straight curve.
  using B = ExactBackend;
  using Q = ExactBackend::FT;
  ConstructionContext<B> ctx;
  ctx.mu = Q(1, 100);
  const Piece<B> p = left_piece(Poly<Q>{{0, 0}, {2, 0}});
  const auto f = RbgConstruction<B>::frame(p, 0, ctx);
  ASSERT_TRUE(f);
  const auto hs = rbg::common_region<B>(*f);
  EXPECT_EQ(rbg::lowest_point(hs, f->axis.n), (Vec2<Q>{0, 0}));
  EXPECT_EQ(rbg::tip_base(hs, f->p, f->axis.d, f->axis.n), (Vec2<Q>{1, 0}));
  const auto pl = RbgConstruction<B>::place(*f, p, ctx);
  ASSERT_TRUE(pl);
  // d = (1, 0) (unit in the 1-norm), n = (0, 1): tip = (1, mu w^2 / w_hat) = (1, 2/100).
  EXPECT_EQ(pl->tip, (Vec2<Q>{1, Q(1, 50)}));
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
