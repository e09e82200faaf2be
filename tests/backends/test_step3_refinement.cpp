// Step (3) with Delaunay refinement (`--step3 cdt`, issue 12; BG Sec. 3.4
// (3) asks only for a triangulation of the straight region that keeps the
// guarding triangles): on every construction x backend, every fixture mesh
// is certified by the independent verifier, the smallest angle of every
// straight triangle is at least the criterion (checked exactly, with a
// cosine test independent of the mesher's sine test) unless a guard edge
// blocks the refinement (the circumcentre lies in a guard edge's closed
// diametral disk or behind it; BG Sec. 3.4 (4): a curved element's straight
// sides take no vertex), and BG Fig. 19's 1e-30 degree corner, where the
// float backend fails with the plain triangulation, is meshed and certified.
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "backends/pipeline.hpp"
#include "backends/triangulate_domain.hpp"
#include "core/curve_io.hpp"
#include "datasets_gen/named.hpp"
#include "tests/backends/backend_types.hpp"
#include "tests/backends/pipeline_oracle.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

const std::string kFixtures = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/";
using Q = Vec2<Rational>;

template <class T>
class Step3RefinementTest : public ::testing::Test {};
TYPED_TEST_SUITE(Step3RefinementTest, AllVariants, VariantName);

template <class T>
PipelineResult<typename T::Backend::MeshFT> run(const CurveSet& set, const std::string& step3) {
  PipelineOptions opt;
  opt.construction = T::construction;
  opt.step3 = *parse_step3(step3);
  return run_pipeline<typename T::Backend>(set, opt);
}


Rational orient(const Q& a, const Q& b, const Q& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

/// Every angle of (a, b, c) is >= alpha, where cos^2 alpha = 1 - sin2
/// (an angle theta >= alpha iff cos theta <= cos alpha: dot <= 0, or
/// dot^2 <= cos^2 alpha |u|^2 |v|^2).
bool angles_at_least(const Q& a, const Q& b, const Q& c, const Rational& sin2) {
  const Q* p[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    const Q u = *p[(i + 1) % 3] - *p[i], v = *p[(i + 2) % 3] - *p[i];
    const Rational d = dot(u, v);
    if (sgn(d) <= 0) continue;
    if (d * d > (1 - sin2) * dot(u, u) * dot(v, v)) return false;
  }
  return true;
}

/// The sine bound the pipeline uses for an angle in degrees (its documented rule).
Rational sin2_of(double degrees) {
  const double s = std::sin(degrees * 3.14159265358979323846 / 180);
  return rational_from_double(s * s);
}

/// The mesh's triangles as exact points, and its guard edges (the straight
/// sides b-o, o-a of every curved element (a, b, o)).
struct MeshView {
  std::vector<Q> v;
  std::vector<std::array<std::size_t, 3>> straight;
  std::set<std::pair<std::size_t, std::size_t>> guard;
  /// Per guard edge, a box in doubles around its closed diametral disk (which
  /// contains the edge), widened by far more than the doubles' error: a
  /// point or segment outside it can neither encroach nor meet the edge, so
  /// the exact tests below only run on the edges whose box it touches.
  struct Box {
    double x0, y0, x1, y1;
    std::size_t p, q;
  };
  std::vector<Box> boxes;
  std::map<std::size_t, std::vector<std::size_t>> incident;  ///< vertex -> triangles (straight: index, curved: npos)
};
template <class FT>
MeshView view(const Mesh<FT>& m) {
  MeshView w;
  for (const auto& p : m.vertices) w.v.push_back({number_cast<Rational>(p.x), number_cast<Rational>(p.y)});
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const std::array<std::size_t, 3> f{std::size_t(m.triangles[t][0]), std::size_t(m.triangles[t][1]),
                                       std::size_t(m.triangles[t][2])};
    if (m.curved[t]) {
      w.guard.insert({std::min(f[1], f[2]), std::max(f[1], f[2])});
      w.guard.insert({std::min(f[2], f[0]), std::max(f[2], f[0])});
      for (auto i : f) w.incident[i].push_back(std::size_t(-1));
    } else {
      for (auto i : f) w.incident[i].push_back(w.straight.size());
      w.straight.push_back(f);
    }
  }
  for (const auto& [p, q] : w.guard) {
    const double mx = (to_double(w.v[p].x) + to_double(w.v[q].x)) / 2, my = (to_double(w.v[p].y) + to_double(w.v[q].y)) / 2;
    const double r = std::hypot(to_double(w.v[p].x) - to_double(w.v[q].x), to_double(w.v[p].y) - to_double(w.v[q].y)) / 2;
    const double pad = r * 1e-6 + (std::fabs(mx) + std::fabs(my)) * 1e-9 + 1e-300;
    w.boxes.push_back({mx - r - pad, my - r - pad, mx + r + pad, my + r + pad, p, q});
  }
  return w;
}

/// The refinement could not fix (a, b, c): its exact circumcentre lies in the
/// closed diametral disk of a guard edge or the segment from its centroid to
/// the circumcentre meets a guard edge.
bool blocked_by_a_guard_edge(const MeshView& w, const Q& a, const Q& b, const Q& c) {
  const Q cc = exact_circumcenter(a, b, c);
  const Q g{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3};
  const double cx = to_double(cc.x), cy = to_double(cc.y), gx = to_double(g.x), gy = to_double(g.y);
  const bool finite = std::isfinite(cx) && std::isfinite(cy);
  const double pad = (std::fabs(cx) + std::fabs(cy) + std::fabs(gx) + std::fabs(gy)) * 1e-9 + 1e-300;
  const double x0 = std::min(cx, gx) - pad, x1 = std::max(cx, gx) + pad, y0 = std::min(cy, gy) - pad,
               y1 = std::max(cy, gy) + pad;
  for (const auto& e : w.boxes) {
    if (finite && (e.x1 < x0 || x1 < e.x0 || e.y1 < y0 || y1 < e.y0)) continue;
    if (encroaches(cc, w.v[e.p], w.v[e.q]) || segments_meet(g, cc, w.v[e.p], w.v[e.q])) return true;
  }
  return false;
}

/// Triangle s is one of the three made by Sec. 3.4 (3)'s split of a triangle
/// touching two guarding triangles: a corner of s has exactly three incident
/// triangles, all straight; the parent is the triangle of their outer corners.
std::optional<std::array<Q, 3>> split_parent(const MeshView& w, std::size_t s) {
  for (const std::size_t m : w.straight[s]) {
    const auto& inc = w.incident.at(m);
    if (inc.size() != 3) continue;
    std::set<std::size_t> outer;
    bool all_straight = true;
    for (const std::size_t t : inc) {
      if (t == std::size_t(-1)) { all_straight = false; break; }
      for (const std::size_t i : w.straight[t])
        if (i != m) outer.insert(i);
    }
    if (!all_straight || outer.size() != 3) continue;
    std::array<Q, 3> p;
    std::size_t k = 0;
    for (const std::size_t i : outer) p[k++] = w.v[i];
    if (sgn(orient(p[0], p[1], p[2])) < 0) std::swap(p[1], p[2]);
    return p;
  }
  return std::nullopt;
}

/// Straight triangle s is exempt from the criteria: a guard edge blocks its
/// refinement, or it is a split child of a triangle so blocked.
bool exempt(const MeshView& w, std::size_t s) {
  const auto& f = w.straight[s];
  if (blocked_by_a_guard_edge(w, w.v[f[0]], w.v[f[1]], w.v[f[2]])) return true;
  const auto p = split_parent(w, s);
  return p && blocked_by_a_guard_edge(w, (*p)[0], (*p)[1], (*p)[2]);
}

struct AngleAudit {
  std::size_t below = 0;    ///< straight triangles with an angle below the bound
  std::size_t blocked = 0;  ///< of those, blocked by a guard edge (directly or as a split child)
};

template <class FT>
AngleAudit audit(const Mesh<FT>& m, const Rational& sin2) {
  const MeshView w = view(m);
  AngleAudit a;
  for (std::size_t s = 0; s < w.straight.size(); ++s) {
    const auto& f = w.straight[s];
    if (angles_at_least(w.v[f[0]], w.v[f[1]], w.v[f[2]], sin2)) continue;
    ++a.below;
    if (exempt(w, s)) ++a.blocked;
  }
  return a;
}

TEST(Step3Option, ParsesPlainAndCdtAndRefusesBadValues) {
  EXPECT_FALSE(parse_step3("plain")->refine);
  const auto d = parse_step3("cdt");
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->refine);
  EXPECT_EQ(d->text(), "cdt:20.7,0");
  const auto s = parse_step3("cdt:25,1/8");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->text(), "cdt:25,1/8");
  EXPECT_EQ(s->size_value(), Rational(1, 8));
  EXPECT_EQ(parse_step3(s->text()), s);
  std::string why;
  for (const char* bad : {"cdt:0", "cdt:31", "cdt:-5", "cdt:abc", "cdt:20,-1", "cdt:20,", "cdtx", "delaunay", "cdt:nan"}) {
    EXPECT_FALSE(parse_step3(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
  // The option is part of the variant's name (task keys, result rows) and
  // absent from it by default, so plain keys are unchanged.
  Variant v{ConstructionId::bg, "float", "1e-2", OPoint::midpoint, *d};
  EXPECT_EQ(v.name(), "bg/float+step3=cdt:20.7,0");
  EXPECT_EQ(parse_variant_name(v.name())->step3, *d);
  v.o_point = OPoint::p0;
  EXPECT_EQ(parse_variant_name(v.name())->name(), v.name());
  EXPECT_EQ((Variant{ConstructionId::bg, "float", "1e-2", OPoint::midpoint, {}}.name()), "bg/float");
}

// Every fixture: certified (regular, conforming, C0, partition; rounded
// conformance for doubles), every straight triangle's angles >= the bound
// unless a guard edge blocks the refinement, the step 3 counters add up.
TYPED_TEST(Step3RefinementTest, FixturesAreCertifiedAndStraightAnglesMeetTheCriterion) {
  using B = typename TypeParam::Backend;
  std::ifstream in(kFixtures + "expected.json");
  const nlohmann::json all = nlohmann::json::parse(in);
  ASSERT_GE(all["fixtures"].size(), 10u);
  for (const auto& fx : all["fixtures"]) {
    SCOPED_TRACE(fx["name"].get<std::string>());
    const CurveSet set = read_curves(kFixtures + fx["file"].get<std::string>());
    const auto plain = run<TypeParam>(set, "plain");
    const auto r = run<TypeParam>(set, "cdt");
    if (!plain.ok && plain.failed_step < Step::triangulate) {
      // Steps (1)-(2) do not depend on the option.
      EXPECT_FALSE(r.ok);
      EXPECT_EQ(r.failed_step, plain.failed_step);
      EXPECT_EQ(r.reason, plain.reason);
      continue;
    }
    ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
    // The curved elements are the plain run's: step (3) refines around them.
    if (plain.ok) {
      EXPECT_EQ(r.stats.curved_elements, plain.stats.curved_elements);
    }
    EXPECT_GE(r.stats.straight_elements, 1u);
    const auto rep = certify(r, set);
    EXPECT_TRUE(rep.certified()) << rep.summary();
    const AngleAudit a = audit(r.mesh, sin2_of(20.7));
    EXPECT_EQ(a.blocked, a.below) << a.below - a.blocked << " straight triangles below 20.7 deg not blocked";
    EXPECT_EQ(r.stats.count("step3", "refused_unreached"), 0u);
    if (std::is_same_v<B, ExactBackend>) {
      EXPECT_EQ(r.stats.count("step3", "refused_rounding"), 0u);
    }
    EXPECT_LE(r.stats.count("step3", "bad_triangles_left"),
              r.stats.count("step3", "refused_guard") + r.stats.count("step3", "refused_rounding"));
  }
}

// BG Sec. 5, Fig. 19: two curves meeting at 1e-30 degrees (`bguard gen
// bg-fig19`, the fixture corner1e30.json, which the typed test above runs on
// every variant). With the plain triangulation a straight triangle runs from
// the corner to the rectangle and is thinner than an ulp at its far end; the
// float backend then retries steps (3)-(5) with step (3) refined only around
// the failed triangles (issue 11). Refined everywhere (--step3 cdt) it is
// meshed as well, with more straight triangles: the retry's refinement is
// local, and triangles outside its regions keep the plain triangulation's
// angles.
TEST(Step3Fig19, FloatRetryRefinesLocallyAndIsCertified) {
  const auto inst = gen::named_instances("bg-fig19").front();
  PipelineOptions opt;
  const auto plain = run_pipeline<FloatBackend>(inst.set, opt);
  ASSERT_TRUE(plain.ok) << step_name(plain.failed_step) << ": " << plain.reason;
  EXPECT_EQ(plain.stats.count("step3", "refinement_retries"), 1u);
  EXPECT_GT(plain.stats.count("step3", "steiner_points"), 0u);
  EXPECT_TRUE(certify(plain, inst.set).certified());
  opt.step3 = *parse_step3("cdt");
  const auto r = run_pipeline<FloatBackend>(inst.set, opt);
  ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
  EXPECT_EQ(r.stats.curved_elements, 408u);  // 2 x 204 guarded pieces, as the exact backend's (expected.json)
  EXPECT_EQ(plain.stats.curved_elements, 408u);
  EXPECT_LT(plain.stats.straight_elements, r.stats.straight_elements);
  EXPECT_GT(r.stats.count("step3", "steiner_points"), 0u);
  EXPECT_EQ(r.stats.count("step3", "refused_rounding"), 0u);
  const auto rep = certify(r, inst.set);
  EXPECT_TRUE(rep.certified()) << rep.summary();
  const AngleAudit a = audit(r.mesh, sin2_of(20.7));
  EXPECT_EQ(a.blocked, a.below);
}

// The size criterion: with SIZE every straight edge is at most SIZE long
// (exactly), again unless a guard edge blocks the refinement; and a larger
// angle (30 deg) is met the same way.
TYPED_TEST(Step3RefinementTest, SizeAndAngleCriteriaHoldExactly) {
  const CurveSet set = read_curves(kFixtures + "fig3_cubic.json");
  const auto r = run<TypeParam>(set, "cdt:30,1/4");
  ASSERT_TRUE(r.ok) << step_name(r.failed_step) << ": " << r.reason;
  EXPECT_TRUE(certify(r, set).certified());
  const Rational max2 = Rational(1, 16);
  auto long_triangles = [&](const MeshView& w, std::size_t* not_exempt) {
    std::size_t n = 0;
    for (std::size_t s = 0; s < w.straight.size(); ++s) {
      const auto& f = w.straight[s];
      bool too_long = false;
      for (int e = 0; e < 3; ++e) {
        const Q d = w.v[f[(e + 1) % 3]] - w.v[f[e]];
        too_long = too_long || dot(d, d) > max2;
      }
      if (!too_long) continue;
      ++n;
      if (not_exempt && !exempt(w, s)) ++*not_exempt;
    }
    return n;
  };
  std::size_t not_exempt = 0;
  long_triangles(view(r.mesh), &not_exempt);
  EXPECT_EQ(not_exempt, 0u);
  const AngleAudit a = audit(r.mesh, sin2_of(30));
  EXPECT_EQ(a.blocked, a.below);
  // Not vacuous: the plain triangulation has straight triangles with edges
  // longer than 1/4.
  const auto plain = run<TypeParam>(set, "plain");
  ASSERT_TRUE(plain.ok);
  EXPECT_GT(long_triangles(view(plain.mesh), nullptr), 0u);
}

}  // namespace
}  // namespace bguard::test
