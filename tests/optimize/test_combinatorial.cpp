// Combinatorial optimisation (issue 12; BG 2020 Sec. 4.2, App. C.2-C.3):
// each operator on hand-made meshes with exact expected control points, each
// refusing a move that would fold an element (certified irregular by the det
// J bound), and remeshing of generated instances on every construction x
// backend certified by the verifier.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "backends/pipeline.hpp"
#include "datasets_gen/datasets.hpp"
#include "optimize/collapse_edge.hpp"
#include "optimize/combinatorial.hpp"
#include "optimize/flip_edge.hpp"
#include "optimize/half_edge_mesh.hpp"
#include "optimize/optimize.hpp"
#include "optimize/quadrature.hpp"
#include "optimize/split_edge.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

using opt::HalfEdgeMesh;
using opt::OpOutcome;
using R = Rational;

Vec2<R> V(R x, R y) { return {x, y}; }

InputCurve line(Vec2<R> a, Vec2<R> b) {
  InputCurve c;
  c.poles = {a, b};
  return c;
}

/// Degree-2 net of the straight triangle (a, b, c): p_ijk = (i a + j b + k c) / 2.
void push_straight(Mesh<R>& m, std::int64_t a, std::int64_t b, std::int64_t c) {
  m.triangles.push_back({a, b, c});
  m.curved.push_back(0);
  const auto& A = m.vertices[std::size_t(a)];
  const auto& B = m.vertices[std::size_t(b)];
  const auto& C = m.vertices[std::size_t(c)];
  const std::size_t base = m.control_points.size();
  m.control_points.resize(base + triangle_point_count(2));
  for (int i = 0; i <= 2; ++i)
    for (int j = 0; i + j <= 2; ++j)
      m.control_points[base + bernstein_index(2, i, j)] = (R(i) * A + R(j) * B + R(2 - i - j) * C) / R(2);
}

void tag(Mesh<R>& m, std::int64_t t, int edge, std::int64_t curve, R t0, R t1) {
  m.curve_edges.push_back(CurveEdge{t, edge, curve, t0, t1});
}

/// A closed pentagon A B C D E of line curves with a reflex corner at D and
/// one interior vertex v = (3, 1/2) joined to every corner (five straight
/// quadratic elements). Collapsing v onto A or flipping v D folds an element.
struct Pentagon {
  CurveSet curves;
  Mesh<R> mesh;
  Pentagon() {
    const std::vector<Vec2<R>> P{V(0, 0), V(4, 0), V(4, 2), V(3, R(6, 5)), V(0, 4), V(3, R(1, 2))};
    curves.domain = DomainMode::closed;
    for (int k = 0; k < 5; ++k) curves.curves.push_back(line(P[std::size_t(k)], P[std::size_t((k + 1) % 5)]));
    mesh.degree = 2;
    mesh.domain = DomainMode::closed;
    mesh.vertices = P;
    for (int k = 0; k < 5; ++k) {
      push_straight(mesh, 5, k, (k + 1) % 5);
      tag(mesh, k, 1, k, 0, 1);  // edge 1: corner k -> k + 1 on curve k
    }
  }
};

/// A closed region bounded by a quadratic curve A -> B (middle pole (2, -1))
/// split at t = 1/2 into two mesh edges, and the lines B -> C and C -> A.
struct Bulge {
  CurveSet curves;
  Mesh<R> mesh;
  Bulge() {
    curves.domain = DomainMode::closed;
    InputCurve q;
    q.poles = {V(0, 0), V(2, -1), V(4, 0)};
    curves.curves = {q, line(V(4, 0), V(2, 3)), line(V(2, 3), V(0, 0))};
    mesh.degree = 2;
    mesh.domain = DomainMode::closed;
    mesh.vertices = {V(0, 0), V(2, R(-1, 2)), V(4, 0), V(2, 3)};  // A, M = q(1/2), B, C
    push_straight(mesh, 0, 1, 3);                                // (A, M, C)
    push_straight(mesh, 1, 2, 3);                                // (M, B, C)
    // The curve edges: q on [0, 1/2] and [1/2, 1] (de Casteljau: poles A, (1, -1/2), M and M, (3, -1/2), B).
    mesh.control_points[bernstein_index(2, 1, 1)] = V(1, R(-1, 2));
    mesh.control_points[6 + bernstein_index(2, 1, 1)] = V(3, R(-1, 2));
    tag(mesh, 0, 0, 0, 0, R(1, 2));
    tag(mesh, 1, 0, 0, R(1, 2), 1);
    tag(mesh, 1, 1, 1, 0, 1);
    tag(mesh, 0, 2, 2, 0, 1);
  }
};

struct Fixture {
  opt::BasisTable basis = opt::basis_table(2, opt::energy_rule(2, 0.1));
  opt::CertifyStats certify;
  opt::OperatorContext ctx;
  Fixture() {
    ctx.basis = &basis;
    ctx.e_limit = std::numeric_limits<double>::infinity();
    ctx.certify = &certify;
  }
};

HalfEdgeMesh half_edges(const Mesh<R>& m, const CurveSet& c, std::optional<opt::MeshModel>& model) {
  model.emplace(m, c, opt::ModelOptions{});
  return opt::build_half_edge_mesh(*model, m, std::vector<double>(m.vertices.size(), 1.0));
}

opt::VH vh(int i) { return opt::VH{i}; }

verify::VerifyReport verified(const Mesh<R>& m, const CurveSet& c) { return verify::verify_mesh(m, c, {}); }

TEST(CombinatorialOperators, PentagonFixtureIsCertified) {
  Pentagon p;
  EXPECT_TRUE(verified(p.mesh, p.curves).certified()) << verified(p.mesh, p.curves).summary();
}

TEST(CombinatorialOperators, CollapseThatWouldFoldIsRefusedAsIrregular) {
  Pentagon p;
  Fixture fx;
  std::optional<opt::MeshModel> model;
  HalfEdgeMesh h = half_edges(p.mesh, p.curves, model);
  // v -> A: the new element (A, C, D) has C, D clockwise seen from A.
  EXPECT_EQ(opt::try_collapse(h, h.om.find_halfedge(vh(5), vh(0)), fx.ctx), OpOutcome::refused_irregular);
  EXPECT_EQ(opt::to_mesh(h).triangles, p.mesh.triangles);  // unchanged
  EXPECT_GT(fx.certify.refused, 0u);
  // A corner (a curve end point) is never collapsed.
  EXPECT_EQ(opt::try_collapse(h, h.om.find_halfedge(vh(0), vh(5)), fx.ctx), OpOutcome::refused_topology);
  // v -> C folds too ((C, D, E) is clockwise); v -> B is legal: (B, C, D), (B, D, E), (B, E, A).
  EXPECT_EQ(opt::try_collapse(h, h.om.find_halfedge(vh(5), vh(2)), fx.ctx), OpOutcome::refused_irregular);
  EXPECT_EQ(opt::try_collapse(h, h.om.find_halfedge(vh(5), vh(1)), fx.ctx), OpOutcome::done);
  const Mesh<R> out = opt::to_mesh(h);
  EXPECT_EQ(out.triangles.size(), 3u);
  EXPECT_TRUE(verified(out, p.curves).certified()) << verified(out, p.curves).summary();
}

TEST(CombinatorialOperators, FlipThatWouldFoldIsRefusedAsIrregular) {
  Pentagon p;
  Fixture fx;
  std::optional<opt::MeshModel> model;
  HalfEdgeMesh h = half_edges(p.mesh, p.curves, model);
  const opt::EH vd = h.om.edge_handle(h.om.find_halfedge(vh(5), vh(3)));
  EXPECT_EQ(opt::try_flip(h, vd, fx.ctx), OpOutcome::refused_irregular);  // (C, D, E) would be clockwise
  EXPECT_EQ(opt::to_mesh(h).triangles, p.mesh.triangles);
  // Curve edges are never flipped.
  EXPECT_EQ(opt::try_flip(h, h.om.edge_handle(h.om.find_halfedge(vh(0), vh(1))), fx.ctx), OpOutcome::refused_topology);
  // v C flips to B D: the new elements are quasi-uniform, exactly.
  const opt::EH vc = h.om.edge_handle(h.om.find_halfedge(vh(5), vh(2)));
  ASSERT_EQ(opt::try_flip(h, vc, fx.ctx), OpOutcome::done);
  EXPECT_TRUE(h.om.find_halfedge(vh(1), vh(3)).is_valid());
  const Mesh<R> out = opt::to_mesh(h);
  ASSERT_TRUE(verified(out, p.curves).certified()) << verified(out, p.curves).summary();
  for (std::size_t t = 0; t < out.triangles.size(); ++t) {
    const auto& T = out.triangles[t];
    for (int i = 0; i <= 2; ++i)
      for (int j = 0; i + j <= 2; ++j)
        EXPECT_EQ(out.control_point(t, i, j),
                  (R(i) * out.vertices[std::size_t(T[0])] + R(j) * out.vertices[std::size_t(T[1])] +
                   R(2 - i - j) * out.vertices[std::size_t(T[2])]) / R(2));
  }
}

TEST(CombinatorialOperators, SplitBisectsExactly) {
  Pentagon p;
  Fixture fx;
  std::optional<opt::MeshModel> model;
  HalfEdgeMesh h = half_edges(p.mesh, p.curves, model);
  // Interior edge v A: the new vertex is its midpoint (3/2, 1/4), free.
  ASSERT_EQ(opt::try_split(h, h.om.edge_handle(h.om.find_halfedge(vh(5), vh(0))), fx.ctx), OpOutcome::done);
  EXPECT_EQ(h.vd(vh(6)).p, V(R(3, 2), R(1, 4)));
  EXPECT_EQ(h.vd(vh(6)).kind, opt::VertexKind::free);
  // Curve edge A B: the new vertex is on the curve at t = 1/2, (2, 0), and slides.
  ASSERT_EQ(opt::try_split(h, h.om.edge_handle(h.om.find_halfedge(vh(0), vh(1))), fx.ctx), OpOutcome::done);
  EXPECT_EQ(h.vd(vh(7)).p, V(2, 0));
  EXPECT_EQ(h.vd(vh(7)).kind, opt::VertexKind::on_curve);
  EXPECT_EQ(h.vd(vh(7)).t, R(1, 2));
  const Mesh<R> out = opt::to_mesh(h);
  EXPECT_EQ(out.triangles.size(), 5u + 2u + 1u);
  EXPECT_TRUE(verified(out, p.curves).certified()) << verified(out, p.curves).summary();
  // The split mesh is a valid start again (the model accepts its tags).
  EXPECT_NO_THROW(opt::MeshModel(out, p.curves, opt::ModelOptions{}));
}

TEST(CombinatorialOperators, CollapseAlongCurveMergesIntoTheExactRestriction) {
  Bulge b;
  Fixture fx;
  ASSERT_TRUE(verified(b.mesh, b.curves).certified()) << verified(b.mesh, b.curves).summary();
  std::optional<opt::MeshModel> model;
  HalfEdgeMesh h = half_edges(b.mesh, b.curves, model);
  EXPECT_EQ(h.vd(vh(1)).kind, opt::VertexKind::on_curve);
  // M only along its curve: not toward C.
  EXPECT_EQ(opt::try_collapse(h, h.om.find_halfedge(vh(1), vh(3)), fx.ctx), OpOutcome::refused_topology);
  ASSERT_EQ(opt::try_collapse(h, h.om.find_halfedge(vh(1), vh(2)), fx.ctx), OpOutcome::done);
  const Mesh<R> out = opt::to_mesh(h);
  ASSERT_EQ(out.triangles.size(), 1u);
  // The merged edge is q on [0, 1]: the curve's own poles (A, (2, -1), B).
  const std::size_t t = 0;
  const auto& T = out.triangles[t];
  const int a = T[0] == 0 ? 0 : T[1] == 0 ? 1 : 2;  // corner of A; A -> B is edge a
  const std::vector<std::size_t> lay = opt::edge_layout(2, a);
  EXPECT_EQ(out.control_points[lay[0]], V(0, 0));
  EXPECT_EQ(out.control_points[lay[1]], V(2, -1));
  EXPECT_EQ(out.control_points[lay[2]], V(4, 0));
  EXPECT_TRUE(verified(out, b.curves).certified()) << verified(out, b.curves).summary();
}

TEST(ElementNets, BisectionIsTheParentMapOnTheHalfExactly) {
  // A cubic rational net with arbitrary exact points and weights: each half's
  // map at a point q equals the parent's at the mapped point (evaluation as
  // the blossom with all three arguments equal, the general path).
  const int n = 3;
  std::vector<Vec2<R>> p;
  std::vector<R> w;
  for (std::size_t q = 0; q < triangle_point_count(n); ++q) {
    p.push_back(V(R(int(q * q % 7), 3) + R(int(q)), R(int(q * 5 % 11), 4)));
    w.push_back(R(int(q % 4) + 1, 2));
  }
  const R h(1, 2);
  const opt::Bary A{1, 0, 0}, B{0, 1, 0}, C{0, 0, 1}, M{h, h, 0}, q{R(1, 5), R(1, 3), R(7, 15)};
  auto eval = [&](const std::vector<Vec2<R>>& net, const std::vector<R>& wt, const opt::Bary& u) {
    std::vector<Vec2<R>> out;
    std::vector<R> ow;
    opt::sub_net(n, net, wt, {u, u, u}, out, ow);
    return out[0];
  };
  for (const auto& d : {std::array<opt::Bary, 3>{A, M, C}, std::array<opt::Bary, 3>{M, B, C}}) {
    std::vector<Vec2<R>> sp;
    std::vector<R> sw;
    opt::sub_net(n, p, w, d, sp, sw);
    opt::Bary mapped;
    for (int c = 0; c < 3; ++c) mapped[std::size_t(c)] = q[0] * d[0][std::size_t(c)] + q[1] * d[1][std::size_t(c)] + q[2] * d[2][std::size_t(c)];
    EXPECT_EQ(eval(sp, sw, q), eval(p, w, mapped));
  }
}

TEST(CombinatorialOperators, ELimitRefusesAnOtherwiseLegalFlip) {
  Pentagon p;
  Fixture fx;
  fx.ctx.e_limit = 2.0;  // below every element's E_conf (2 is the minimum, equilateral)
  std::optional<opt::MeshModel> model;
  HalfEdgeMesh h = half_edges(p.mesh, p.curves, model);
  EXPECT_EQ(opt::try_flip(h, h.om.edge_handle(h.om.find_halfedge(vh(5), vh(2))), fx.ctx), OpOutcome::refused_limit);
  EXPECT_EQ(opt::to_mesh(h).triangles, p.mesh.triangles);  // unchanged
  // The same flip without the limit is done (FlipThatWouldFoldIsRefusedAsIrregular): the limit alone refused it.
  Fixture unlimited;
  HalfEdgeMesh h2 = half_edges(p.mesh, p.curves, model);
  EXPECT_EQ(opt::try_flip(h2, h2.om.edge_handle(h2.om.find_halfedge(vh(5), vh(2))), unlimited.ctx), OpOutcome::done);
}

TEST(Gradation, ThresholdHalvesAndClampsAtFour) {
  EXPECT_EQ(opt::threshold(100, 0), 100);
  EXPECT_EQ(opt::threshold(100, 1), 50);
  EXPECT_EQ(opt::threshold(100, 4), 6.25);
  EXPECT_EQ(opt::threshold(100, 5), 4);
  EXPECT_EQ(opt::threshold(3, 0), 4);
}

TEST(Gradation, AdaptiveUpdateHalvesAtBadVerticesAndGrowsElsewhere) {
  Pentagon p;
  opt::SizingField s;
  s.adaptive = std::make_pair(0.5, 3.0);
  std::vector<double> targets = opt::initial_targets(s, p.mesh.vertices.size());
  EXPECT_EQ(targets, std::vector<double>(6, 3.0));
  // Element 0 (v, A, B) bad: v, A, B halve; C, D, E would grow but are at l_max.
  std::vector<double> e(5, 3.0);
  e[0] = 10;
  opt::update_targets(s, p.mesh, e, 4.0, targets);
  EXPECT_EQ(targets, (std::vector<double>{1.5, 1.5, 3.0, 3.0, 3.0, 1.5}));
  std::fill(e.begin(), e.end(), 3.0);
  opt::update_targets(s, p.mesh, e, 4.0, targets);
  EXPECT_EQ(targets, (std::vector<double>{2.25, 2.25, 3.0, 3.0, 3.0, 2.25}));
}

// --- remeshing generated instances, every construction x backend ---

template <class T>
class RemeshVariants : public ::testing::Test {};
TYPED_TEST_SUITE(RemeshVariants, AllVariants, VariantName);

CurveSet generated(const std::string& dataset, std::size_t curves, int degree, bool rational) {
  gen::GenParams p;
  p.dataset = dataset;
  p.count = 1;
  p.curves = curves;
  p.degree = degree;
  p.rational = rational;
  EXPECT_EQ(gen::validate(p), "");
  return gen::generate_instance(p, 0).set;
}

double bbox_diagonal(const CurveSet& s) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& c : s.curves)
    for (const auto& q : c.poles) {
      lo[0] = std::min(lo[0], q.x.get_d()), hi[0] = std::max(hi[0], q.x.get_d());
      lo[1] = std::min(lo[1], q.y.get_d()), hi[1] = std::max(hi[1], q.y.get_d());
    }
  return std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
}

template <class V>
void remesh_and_verify(const CurveSet& set, opt::OptimizeOptions o) {
  using B = typename V::Backend;
  constexpr bool doubles = std::is_same_v<typename B::FT, double>;
  PipelineOptions po;
  po.construction = V::construction;
  PipelineResult<typename B::MeshFT> pr = run_pipeline<B>(set, po);
  ASSERT_TRUE(pr.ok) << pr.reason;
  const Mesh<R> in = exact_copy(pr.mesh);
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, doubles, o);
  ASSERT_EQ(r.outcome, opt::OptimizeResult::Outcome::ok) << r.reason;
  verify::VerifyOptions vo;
  if (doubles) vo.conformance = verify::ConformanceMode::rounded;
  const verify::VerifyReport rep = verify::verify_mesh(r.mesh, set, vo);
  EXPECT_TRUE(rep.certified()) << rep.summary();
  const auto& rs = r.stats.remesh;
  std::printf("[ figures  ] %zu -> %zu elements; split %zu/%zu, collapse %zu/%zu/%zu, flip %zu/%zu/%zu "
              "(done/irregular/E_limit); min SJ %.3g -> %.3g, E_conf max %.4g -> %.4g\n",
              r.stats.before.elements, r.stats.after.elements, rs.split.done, rs.split.refused_irregular,
              rs.collapse.done, rs.collapse.refused_irregular, rs.collapse.refused_limit, rs.flip.done,
              rs.flip.refused_irregular, rs.flip.refused_limit, r.stats.before.sj_min, r.stats.after.sj_min,
              r.stats.before.econf_max, r.stats.after.econf_max);
  EXPECT_TRUE(r.stats.remeshed);
  EXPECT_EQ(rs.iterations.size(), std::size_t(o.remesh_iterations));
  EXPECT_GT(rs.split.done + rs.collapse.done + rs.flip.done, 0u);
  if (o.iterations > 0) {
    // The geometric phases' objectives: the first phase's start and the last
    // phase's end (they were never accumulated, so always 0 before).
    EXPECT_GT(rs.geometric.objective_before, 0.0);
    EXPECT_GT(rs.geometric.objective_after, 0.0);
    EXPECT_TRUE(std::isfinite(rs.geometric.objective_before) && std::isfinite(rs.geometric.objective_after));
  }
  if (doubles) {
    for (const auto& q : r.mesh.control_points) EXPECT_TRUE(exact_double(q.x) && exact_double(q.y));
    for (const auto& w : r.mesh.weights) EXPECT_TRUE(exact_double(w));
  }
}

TYPED_TEST(RemeshVariants, UniformPolynomialCIsCertified) {
  const CurveSet set = generated("C", 8, 3, false);
  opt::OptimizeOptions o;
  o.target_length = bbox_diagonal(set) / 8;
  o.remesh_iterations = 3;
  o.iterations = 10;
  remesh_and_verify<TypeParam>(set, o);
}

TYPED_TEST(RemeshVariants, AdaptiveAIsCertified) {
  // Rational curves for the RBG constructions (BG meshes polynomial curves only).
  const CurveSet set = generated("A", 6, 2, TypeParam::construction != ConstructionId::bg);
  const double d = bbox_diagonal(set);
  opt::OptimizeOptions o;
  o.adaptive = std::make_pair(d / 40, d / 6);
  o.remesh_iterations = 3;
  o.iterations = 10;
  remesh_and_verify<TypeParam>(set, o);
}

TYPED_TEST(RemeshVariants, KeepStraightNetworkDIsCertified) {
  const CurveSet set = generated("D", 8, 3, false);
  opt::OptimizeOptions o;
  o.target_length = bbox_diagonal(set) / 10;
  o.keep_straight = true;
  o.remesh_iterations = 2;
  o.iterations = 10;
  remesh_and_verify<TypeParam>(set, o);
}

// RBG Fig. 7: rational cubics with non-unit inner weights. Splits inside
// rational elements give their new vertex the parent's homogeneous weight as
// corner weight; later collapses and flips must end their new edges with it
// (a weight 1 there broke C0 of the weights on these instances).
template <class B>
class RemeshRational : public ::testing::Test {};
TYPED_TEST_SUITE(RemeshRational, AllBackends, BackendName);

TYPED_TEST(RemeshRational, Fig7WeightVectorsAreCertified) {
  using B = TypeParam;
  constexpr bool doubles = std::is_same_v<typename B::FT, double>;
  gen::GenParams gp;
  gp.dataset = "rbg-fig7";
  ASSERT_EQ(gen::validate(gp), "");
  for (std::size_t member = 1; member < 5; ++member) {  // member 0: unit weights (polynomial)
    const CurveSet set = gen::generate_instance(gp, member).set;
    ASSERT_FALSE(set.curves[0].is_polynomial());
    PipelineResult<typename B::MeshFT> pr = run_pipeline<B>(set, PipelineOptions{});
    ASSERT_TRUE(pr.ok) << pr.reason;
    opt::OptimizeOptions o;
    o.target_length = bbox_diagonal(set) / 6;
    o.remesh_iterations = 2;
    o.iterations = 5;
    const opt::OptimizeResult r = opt::optimize_mesh(exact_copy(pr.mesh), set, doubles, o);
    ASSERT_EQ(r.outcome, opt::OptimizeResult::Outcome::ok) << "member " << member << ": " << r.reason;
    verify::VerifyOptions vo;
    if (doubles) vo.conformance = verify::ConformanceMode::rounded;
    const verify::VerifyReport rep = verify::verify_mesh(r.mesh, set, vo);
    EXPECT_TRUE(rep.certified()) << "member " << member << ": " << rep.summary();
    EXPECT_FALSE(r.mesh.weights.empty());
    EXPECT_GT(r.stats.remesh.split.done, 0u);
  }
}

}  // namespace
}  // namespace bguard::test
