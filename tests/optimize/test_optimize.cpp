// Mesh optimisation (issue 12, optimize/): every optimised mesh certified by
// the verifier (library entry points of `bguard verify`), on both backends,
// polynomial and rational, bbox and closed domains; quality figures before
// and after; a folding move refused by the certificate and by the cost
// evaluation; bad input refused.
#include <gtest/gtest.h>

#include <cmath>

#include "backends/pipeline.hpp"
#include "core/curve_io.hpp"
#include "datasets_gen/datasets.hpp"
#include "optimize/certify.hpp"
#include "optimize/compressed_cost.hpp"
#include "optimize/element_energy.hpp"
#include "optimize/optimize.hpp"
#include "optimize/quadrature.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::test {
namespace {

CurveSet generated(const std::string& dataset, std::size_t curves, int degree = 3, bool rational = false,
                   std::size_t index = 0) {
  gen::GenParams p;
  p.dataset = dataset;
  p.count = index + 1;
  p.curves = curves;
  p.degree = degree;
  p.rational = rational;
  EXPECT_EQ(gen::validate(p), "");
  return gen::generate_instance(p, index).set;
}

CurveSet named(const std::string& figure, std::size_t member = 0) {
  gen::GenParams p;
  p.dataset = figure;
  EXPECT_EQ(gen::validate(p), "");
  return gen::generate_instance(p, member).set;
}

template <class B>
Mesh<Rational> mesh_of(const CurveSet& set) {
  PipelineResult<typename B::MeshFT> r = run_pipeline<B>(set, PipelineOptions{});
  EXPECT_TRUE(r.ok) << r.reason;
  return exact_copy(r.mesh);
}

template <class B>
constexpr bool is_float() { return std::is_same_v<typename B::FT, double>; }

/// `bguard verify`'s verdict (rounded conformance for float meshes, as bench does).
template <class B>
verify::VerifyReport verify_as_cli(const Mesh<Rational>& m, const CurveSet& set) {
  verify::VerifyOptions vo;
  if (is_float<B>()) vo.conformance = verify::ConformanceMode::rounded;
  return verify::verify_mesh(m, set, vo);
}

bool all_doubles(const Mesh<Rational>& m) {
  for (const auto& p : m.control_points)
    if (!exact_double(p.x) || !exact_double(p.y)) return false;
  for (const auto& w : m.weights)
    if (!exact_double(w)) return false;
  return true;
}

template <class B>
class OptimizeTyped : public ::testing::Test {};
TYPED_TEST_SUITE(OptimizeTyped, AllBackends, BackendName);

template <class B>
void expect_certified_and_better(const CurveSet& set, const opt::OptimizeOptions& o = {}) {
  const Mesh<Rational> in = mesh_of<B>(set);
  ASSERT_TRUE(verify_as_cli<B>(in, set).certified());
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, is_float<B>(), o);
  ASSERT_EQ(r.outcome, opt::OptimizeResult::Outcome::ok) << r.reason;
  const verify::VerifyReport rep = verify_as_cli<B>(r.mesh, set);
  EXPECT_TRUE(rep.certified()) << rep.summary();
  EXPECT_EQ(r.mesh.triangles, in.triangles);
  if (is_float<B>()) EXPECT_TRUE(all_doubles(r.mesh));
  // The objective falls (every accepted step decreased it) and the worst
  // element's scaled Jacobian (the verifier's sampling) does not.
  const auto& b = r.stats.before;
  const auto& a = r.stats.after;
  std::printf("[ figures  ] %s: objective %.6g -> %.6g, min SJ %.6g -> %.6g, E_conf mean %.6g -> %.6g, max %.6g -> %.6g\n",
              B::name, r.stats.geometric.objective_before, r.stats.geometric.objective_after, b.sj_min, a.sj_min,
              b.econf_mean, a.econf_mean, b.econf_max, a.econf_max);
  EXPECT_LT(r.stats.geometric.objective_after, r.stats.geometric.objective_before);
  EXPECT_GT(r.stats.geometric.accepted_steps, 0);
  EXPECT_GE(a.sj_min, b.sj_min);
  EXPECT_FALSE(r.stats.geometric.reverted);
}

TYPED_TEST(OptimizeTyped, BboxPolynomialInstanceIsCertifiedAndBetter) {
  expect_certified_and_better<TypeParam>(generated("C", 10));
}

TYPED_TEST(OptimizeTyped, NetworkWithBranchPointsIsCertified) {
  expect_certified_and_better<TypeParam>(generated("D", 12, 2));
}

TYPED_TEST(OptimizeTyped, ClosedDomainIsCertified) {
  expect_certified_and_better<TypeParam>(generated("A", 12, 2));
}

TYPED_TEST(OptimizeTyped, RationalMeshIsCertified) {
  // RBG Fig. 8: exact rational quadratics (arcs), closed domain, cubic rational elements.
  expect_certified_and_better<TypeParam>(named("rbg-fig8"));
}

TYPED_TEST(OptimizeTyped, RationalRandomInstanceIsCertified) {
  expect_certified_and_better<TypeParam>(generated("C", 6, 2, /*rational=*/true));
}

TYPED_TEST(OptimizeTyped, HigherDegreeIsCertified) {
  expect_certified_and_better<TypeParam>(generated("C", 5, 5));
}

TYPED_TEST(OptimizeTyped, LinearMeshIsCertified) {
  expect_certified_and_better<TypeParam>(generated("C", 6, 1));
}

// The paper's solver (App. A: Newton with composite majorization, certified
// backtracking line search) on the same objective.
TYPED_TEST(OptimizeTyped, NewtonSolverIsCertifiedAndBetter) {
  opt::OptimizeOptions o;
  o.newton = true;
  expect_certified_and_better<TypeParam>(generated("C", 10), o);
  expect_certified_and_better<TypeParam>(named("rbg-fig8"), o);
}

TYPED_TEST(OptimizeTyped, VerticesSlideAlongTheCurvesAndEdgesStayExact) {
  const CurveSet set = generated("C", 10);
  const Mesh<Rational> in = mesh_of<TypeParam>(set);
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, is_float<TypeParam>(), {});
  ASSERT_EQ(r.outcome, opt::OptimizeResult::Outcome::ok) << r.reason;
  ASSERT_GT(r.stats.vertices_on_curve, 0u);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < in.curve_edges.size(); ++k)
    moved += in.curve_edges[k].t0 != r.mesh.curve_edges[k].t0 || in.curve_edges[k].t1 != r.mesh.curve_edges[k].t1;
  EXPECT_GT(moved, 0u);
  // The exact backend's edges are exactly on the curves at the new intervals.
  if (!is_float<TypeParam>()) {
    verify::VerifyOptions vo;
    EXPECT_TRUE(verify::verify_mesh(r.mesh, set, vo).conforms_exactly);
  }
}

TYPED_TEST(OptimizeTyped, KeepStraightKeepsStraightEdgesStraight) {
  const CurveSet set = generated("C", 10);
  const Mesh<Rational> in = mesh_of<TypeParam>(set);
  opt::OptimizeOptions o;
  o.keep_straight = true;
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, is_float<TypeParam>(), o);
  ASSERT_EQ(r.outcome, opt::OptimizeResult::Outcome::ok) << r.reason;
  EXPECT_TRUE(verify_as_cli<TypeParam>(r.mesh, set).certified());
  const opt::OptimizeResult free = opt::optimize_mesh(in, set, is_float<TypeParam>(), {});
  // Every edge away from the curves whose control points were collinear stays
  // collinear (exactly: linear combinations of its end points); without
  // --keep-straight some of them curve.
  const int n = in.degree;
  std::set<std::pair<std::int64_t, int>> tagged;
  for (const auto& ce : in.curve_edges) tagged.insert({ce.triangle, ce.edge});
  auto collinear = [&](const Mesh<Rational>& m, std::size_t t, int k) {
    const auto lay = opt::edge_layout(n, k);
    const auto& a = m.control_points[t * m.points_per_triangle() + lay.front()];
    const auto& b = m.control_points[t * m.points_per_triangle() + lay.back()];
    for (const auto pos : lay)
      // Float meshes: a + lambda (b - a) rounded to nearest, so within an ulp of the chord.
      if (is_float<TypeParam>() ? std::fabs(to_double(cross(m.control_points[t * m.points_per_triangle() + pos] - a, b - a))) >
                                       1e-14 * std::sqrt(to_double(dot(b - a, b - a))) * (1 + std::fabs(to_double(a.x)) + std::fabs(to_double(a.y)))
                                 : sgn(cross(m.control_points[t * m.points_per_triangle() + pos] - a, b - a)) != 0)
        return false;
    return true;
  };
  std::size_t straight = 0, kept = 0, curved_without = 0;
  for (std::size_t t = 0; t < in.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (tagged.count({std::int64_t(t), k}) || !collinear(in, t, k)) continue;
      ++straight;
      kept += collinear(r.mesh, t, k);
      curved_without += !collinear(free.mesh, t, k);
    }
  EXPECT_GT(straight, 0u);
  EXPECT_EQ(kept, straight);
  EXPECT_GT(curved_without, 0u);
}

// Exact before/after figures on a small fixture (C, 10 curves, seed 1):
// pinned so that a change of the objective, the solver settings or the
// certificate shows up; the verifier's sampled quality (verify/quality.hpp).
TYPED_TEST(OptimizeTyped, QualityFiguresOnFixture) {
  const CurveSet set = generated("C", 10);
  const Mesh<Rational> in = mesh_of<TypeParam>(set);
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, is_float<TypeParam>(), {});
  ASSERT_EQ(r.outcome, opt::OptimizeResult::Outcome::ok) << r.reason;
  const auto& b = r.stats.before;
  const auto& a = r.stats.after;
  std::printf("[ figures  ] %s: min SJ %.9g -> %.9g, E_conf mean %.9g -> %.9g, max %.9g -> %.9g\n",
              TypeParam::name, b.sj_min, a.sj_min, b.econf_mean, a.econf_mean, b.econf_max, a.econf_max);
  EXPECT_EQ(a.elements, 110u);
  // Pinned (this build's Ceres, single-threaded, CGNR steps; exact: short
  // free choices, backends/short_choices.hpp, with the short axis and net;
  // step 3 flips instead of splits where the shape allows,
  // flip_double_guard_triangles.hpp); relative 1e-6.
  const bool exact = !is_float<TypeParam>();
  auto near = [](double got, double want) { EXPECT_NEAR(got, want, 1e-6 * std::fabs(want)); };
  near(b.sj_min, exact ? 2.78161823e-05 : 2.68319735e-05);
  near(a.sj_min, exact ? 0.0114260546 : 0.0116947094);
  near(b.econf_mean, exact ? 107.300916 : 110.293557);
  near(a.econf_mean, exact ? 5.58978351 : 5.49340237);
  near(b.econf_max, exact ? 3016.24363 : 2606.43635);
  near(a.econf_max, exact ? 27.3949046 : 27.3058914);
}

/// A free interior vertex of triangle t's corner k, if any.
template <class F>
bool find_free_vertex(const opt::MeshModel& m, F&& f) {
  for (std::size_t t = 0; t < m.triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto v = std::size_t(m.input().triangles[t][std::size_t(k)]);
      if (m.vertices()[v].kind == opt::VertexKind::free) return f(t, v), true;
    }
  return false;
}

TYPED_TEST(OptimizeTyped, AFoldingMoveIsRefused) {
  const CurveSet set = generated("C", 10);
  const Mesh<Rational> in = mesh_of<TypeParam>(set);
  opt::MeshModel model(in, set, {false, is_float<TypeParam>()});
  const opt::BasisTable basis = opt::basis_table(in.degree, opt::energy_rule(in.degree, 0.1));
  ASSERT_TRUE(find_free_vertex(model, [&](std::size_t t, std::size_t v) {
    auto values = model.current();
    opt::CertifyStats st;
    ASSERT_TRUE(opt::certify_element(model, t, values, st));
    // Move the vertex through the opposite edge: its reflection in the
    // opposite corners' midpoint folds triangle t.
    const auto& tri = in.triangles[t];
    Vec2<double> mid{0, 0};
    for (int k = 0; k < 3; ++k)
      if (std::size_t(tri[std::size_t(k)]) != v) mid = mid + 0.5 * model.vertices()[std::size_t(tri[std::size_t(k)])].pd;
    const Vec2<double> p = model.vertices()[v].pd;
    std::vector<double> moved = {2 * mid.x - p.x, 2 * mid.y - p.y};
    const int blk = model.vertices()[v].block;
    values[std::size_t(blk)] = moved.data();
    EXPECT_FALSE(opt::certify_element(model, t, values, st));
    EXPECT_GT(st.refused, 0u);
    // The cost evaluation of that element fails (Ceres then rejects the step).
    opt::ElementEnergy E(model, basis, t);
    opt::CertifyStats es;
    auto scratch = model.current();
    E.stats = &es;
    E.scratch = &scratch;
    std::vector<const double*> params;
    for (int b : E.blocks) params.push_back(b == blk ? moved.data() : model.blocks()[std::size_t(b)].value.data());
    std::vector<double> res(opt::ElementEnergy::residual_count(basis));
    EXPECT_FALSE(E(params.data(), res.data()));
    // ... and succeeds at the current state.
    for (std::size_t i = 0; i < E.blocks.size(); ++i) params[i] = model.blocks()[std::size_t(E.blocks[i])].value.data();
    EXPECT_TRUE(E(params.data(), res.data()));
  }));
}

TYPED_TEST(OptimizeTyped, AMeshOfOtherCurvesIsRefused) {
  const CurveSet set = generated("C", 10), other = generated("C", 10, 3, false, 1);
  const Mesh<Rational> in = mesh_of<TypeParam>(set);
  const opt::OptimizeResult r = opt::optimize_mesh(in, other, is_float<TypeParam>(), {});
  EXPECT_EQ(r.outcome, opt::OptimizeResult::Outcome::invalid_input);
  EXPECT_NE(r.reason.find("does not belong to the curves"), std::string::npos) << r.reason;
}

TYPED_TEST(OptimizeTyped, AMeshNotCertifiedRegularIsRefused) {
  const CurveSet set = generated("C", 10);
  Mesh<Rational> in = mesh_of<TypeParam>(set);
  // Triangle 0's interior control point (cubic: one, not shared) far outside: it folds.
  const std::size_t pos = bernstein_index(3, 1, 1);
  in.control_points[pos] = in.control_points[pos] + Vec2<Rational>(Rational(1000), Rational(1000));
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, is_float<TypeParam>(), {});
  EXPECT_EQ(r.outcome, opt::OptimizeResult::Outcome::invalid_input);
  EXPECT_NE(r.reason.find("triangle 0 is not certified regular"), std::string::npos) << r.reason;
}

TYPED_TEST(OptimizeTyped, ADegreeMismatchIsRefused) {
  const CurveSet quadratic = generated("C", 6, 2), cubic = generated("C", 6, 3);
  const Mesh<Rational> in = mesh_of<TypeParam>(quadratic);
  const opt::OptimizeResult r = opt::optimize_mesh(in, cubic, is_float<TypeParam>(), {});
  EXPECT_EQ(r.outcome, opt::OptimizeResult::Outcome::invalid_input);
  EXPECT_NE(r.reason.find("degree mismatch"), std::string::npos) << r.reason;
}

TYPED_TEST(OptimizeTyped, ANonC0MeshIsRefused) {
  const CurveSet set = generated("C", 10);
  Mesh<Rational> in = mesh_of<TypeParam>(set);
  // One copy of a shared edge's inner control point moved: no longer C0.
  for (std::size_t t = 0; t < in.triangles.size(); ++t) {
    const auto lay = opt::edge_layout(3, 0);
    bool boundary_or_tagged = false;
    for (const auto& ce : in.curve_edges) boundary_or_tagged |= ce.triangle == std::int64_t(t) && ce.edge == 0;
    if (boundary_or_tagged) continue;
    in.control_points[t * in.points_per_triangle() + lay[1]].x += Rational(1, 1 << 20);
    break;
  }
  const opt::OptimizeResult r = opt::optimize_mesh(in, set, is_float<TypeParam>(), {});
  EXPECT_EQ(r.outcome, opt::OptimizeResult::Outcome::invalid_input);
  EXPECT_TRUE(r.reason.find("not C0") != std::string::npos || r.reason.find("boundary edge") != std::string::npos) << r.reason;
}

TEST(OptimizeOptions, SizingValuesAreChecked) {
  opt::OptimizeOptions o;
  EXPECT_EQ(opt::validate(o), "");
  for (const double L : {0.0, -1.0, double(std::nan("")), double(INFINITY)}) {
    o.target_length = L;
    EXPECT_NE(opt::validate(o), "") << L;
  }
  o.target_length = 0.5;
  EXPECT_EQ(opt::validate(o), "");
  o.adaptive = std::make_pair(0.1, 0.2);
  EXPECT_NE(opt::validate(o), "");  // both
  o.target_length.reset();
  EXPECT_EQ(opt::validate(o), "");
  o.adaptive = std::make_pair(0.3, 0.2);
  EXPECT_NE(opt::validate(o), "");
}

// App. B quadrature: the collapsed Gauss rule integrates monomials exactly
// to its degree (the integral of u^a v^b over R is a! b! / (a + b + 2)!, here
// relative to the area 1/2).
TEST(OptimizeQuadrature, ExactToItsDegree) {
  auto fact = [](int k) { double r = 1; for (int i = 2; i <= k; ++i) r *= i; return r; };
  for (int d : {1, 2, 4, 6, 10}) {
    const auto rule = opt::triangle_rule(d);
    double wsum = 0;
    for (const auto& q : rule) {
      EXPECT_GT(q.la, 0);
      EXPECT_GT(q.lb, 0);
      EXPECT_GT(q.lc, 0);
      wsum += q.weight;
    }
    EXPECT_NEAR(wsum, 1, 1e-14);
    for (int a = 0; a <= d; ++a)
      for (int b = 0; a + b <= d; ++b) {
        double s = 0;
        for (const auto& q : rule) s += q.weight * std::pow(q.lb, a) * std::pow(q.lc, b);
        EXPECT_NEAR(s, 2 * fact(a) * fact(b) / fact(a + b + 2), 1e-13) << d << " " << a << " " << b;
      }
  }
}

// E_conf = 2 for an equilateral linear element, scale and rotation invariant
// (App. C.1), and the curve pieces in double equal the exact canonical pieces
// to rounding (polynomial and rational).
TEST(OptimizeEnergy, EquilateralIsTwoAndPiecesMatchExact) {
  const double s3 = std::sqrt(3.0);
  double det;
  EXPECT_NEAR(opt::conformal_distortion(1.0, 0.5, 0.0, s3 / 2, &det), 2.0, 1e-15);
  EXPECT_NEAR(opt::conformal_distortion(0.0, -s3, 2.0, 1.0, &det), 2.0, 1e-14);  // rotated, scaled
  const CurveSet set = named("rbg-fig8");
  for (const auto& c : set.curves) {
    const Rational t0(1, 7), t1(5, 6);
    const opt::ExactPiece e = opt::canonical_piece(c, t1, t0, 3, true);
    std::vector<double> x(4), y(4), w(4);
    opt::piece_in(opt::curve_doubles(c), to_double(t1), to_double(t0), 3, x.data(), y.data(), w.data());
    for (int s = 0; s <= 3; ++s) {
      EXPECT_NEAR(x[std::size_t(s)], to_double(e.p[std::size_t(s)].x), 1e-12);
      EXPECT_NEAR(y[std::size_t(s)], to_double(e.p[std::size_t(s)].y), 1e-12);
      EXPECT_NEAR(w[std::size_t(s)], to_double(e.w[std::size_t(s)]), 1e-12);
    }
    EXPECT_EQ(e.w.front(), 1);
    EXPECT_EQ(e.w.back(), 1);
  }
}

// The compressed residual block (optimize/compressed_cost.hpp), with the
// automatic Jacobian and with the closed-form one (polynomial meshes), has
// the uncompressed automatic block's cost, gradient A^T r and Gauss-Newton
// matrix A^T A
// (so Levenberg-Marquardt's steps), to rounding (relative 1e-12 of the
// entries' scale), with every variable free and with one block held
// constant (Ceres passes no Jacobian for it); the last row's derivative is
// 0 (exactly); a residual-only evaluation has the same cost. Every element of a C fixture whose block is compressed.
TYPED_TEST(OptimizeTyped, CompressedElementCostKeepsCostGradientAndGaussNewtonMatrix) {
  const CurveSet set = generated("C", 10);
  const Mesh<Rational> in = mesh_of<TypeParam>(set);
  const opt::MeshModel model(in, set, {false, is_float<TypeParam>()});
  const opt::BasisTable B = opt::basis_table(model.degree(), opt::energy_rule(model.degree(), 0.1));
  const auto values = model.current();
  std::size_t checked = 0;
  for (std::size_t t = 0; t < model.triangles(); ++t)
   for (const bool analytic : {false, true}) {
    auto* E = new opt::ElementEnergy(model, B, t);
    if (E->blocks.empty()) {
      delete E;
      continue;
    }
    E->certify = false;
    auto* inner = new opt::ElementAutoDiffCost(E);
    std::vector<const double*> params;
    std::vector<int> sizes;
    for (const int b : E->blocks) {
      sizes.push_back(int(model.blocks()[std::size_t(b)].value.size()));
      inner->AddParameterBlock(sizes.back());
      params.push_back(values[std::size_t(b)]);
    }
    const int rows = int(opt::ElementEnergy::residual_count(B));
    inner->SetNumResiduals(rows);
    if (!opt::CompressedElementCost::worth_it(*inner)) {
      delete inner;
      continue;
    }
    const opt::CompressedElementCost comp(inner, E, analytic);
    const int out = comp.num_residuals();
    for (const int held : {-1, 0}) {  // -1: every block variable; 0: the first held constant
      // Dense Jacobians (rows x total columns) of both, constant columns 0.
      int m = 0;
      for (const int s : sizes) m += s;
      auto eval = [&](const ceres::CostFunction& f, int nr, std::vector<double>& r, std::vector<double>& J) {
        r.assign(std::size_t(nr), 0.0);
        std::vector<std::vector<double>> jb(sizes.size());
        std::vector<double*> jp(sizes.size(), nullptr);
        for (std::size_t b = 0; b < sizes.size(); ++b)
          if (int(b) != held) jb[b].assign(std::size_t(nr * sizes[b]), 0.0), jp[b] = jb[b].data();
        EXPECT_TRUE(f.Evaluate(params.data(), r.data(), jp.data()));
        J.assign(std::size_t(nr * m), 0.0);
        for (std::size_t b = 0, c0 = 0; b < sizes.size(); c0 += std::size_t(sizes[b]), ++b)
          if (jp[b])
            for (int i = 0; i < nr; ++i)
              for (int k = 0; k < sizes[b]; ++k) J[std::size_t(i * m) + c0 + std::size_t(k)] = jb[b][std::size_t(i * sizes[b] + k)];
      };
      std::vector<double> r0, J0, r1, J1;
      eval(*inner, rows, r0, J0);
      eval(comp, out, r1, J1);
      double cost0 = 0, cost1 = 0, jscale = 0;
      for (const double v : r0) cost0 += v * v;
      for (const double v : r1) cost1 += v * v;
      for (const double v : J0) jscale = std::max(jscale, std::fabs(v));
      EXPECT_NEAR(cost1, cost0, 1e-12 * cost0) << t;
      for (int a = 0; a < m; ++a) {
        double g0 = 0, g1 = 0;
        for (int i = 0; i < rows; ++i) g0 += J0[std::size_t(i * m + a)] * r0[std::size_t(i)];
        for (int i = 0; i < out; ++i) g1 += J1[std::size_t(i * m + a)] * r1[std::size_t(i)];
        EXPECT_NEAR(g1, g0, 1e-12 * jscale * std::sqrt(cost0) * rows) << t << " " << a;
        for (int c = 0; c < m; ++c) {
          double h0 = 0, h1 = 0;
          for (int i = 0; i < rows; ++i) h0 += J0[std::size_t(i * m + a)] * J0[std::size_t(i * m + c)];
          for (int i = 0; i < out; ++i) h1 += J1[std::size_t(i * m + a)] * J1[std::size_t(i * m + c)];
          EXPECT_NEAR(h1, h0, 1e-12 * jscale * jscale * rows) << t << " " << a << " " << c;
        }
      }
      for (int c = 0; c < m; ++c) EXPECT_EQ(J1[std::size_t((out - 1) * m + c)], 0.0);
      // Residual-only: the same cost.
      std::vector<double> r2(static_cast<std::size_t>(out));
      ASSERT_TRUE(comp.Evaluate(params.data(), r2.data(), nullptr));
      double cost2 = 0;
      for (const double v : r2) cost2 += v * v;
      EXPECT_NEAR(cost2, cost0, 1e-12 * cost0) << t;
    }
    ++checked;
  }
  EXPECT_GT(checked, 0u);
}

}  // namespace
}  // namespace bguard::test

// The float meshes' rounding skips numbers that are exactly doubles
// (core/rational.hpp short_dyadic): exactly the zero and normal doubles pass; a
// number that is not one, or a subnormal (k > 1022, conservative), takes the
// nearest-double path, which returns q itself for every double.
TEST(ShortDyadic, ExactlyTheZeroAndNormalDoubles) {
  using bguard::Rational;
  using bguard::short_dyadic;
  const Rational two53 = Rational(mpz_class(1) << 53);
  EXPECT_TRUE(short_dyadic(Rational(0)));
  EXPECT_TRUE(short_dyadic(Rational(-3)));
  EXPECT_TRUE(short_dyadic(Rational(1, 2)));
  EXPECT_TRUE(short_dyadic(Rational(0.1)));  // the double nearest 0.1, exactly
  EXPECT_TRUE(short_dyadic(Rational(-0.1)));
  EXPECT_TRUE(short_dyadic(two53 - 1));
  EXPECT_TRUE(short_dyadic(Rational(mpz_class(1), mpz_class(1) << 1022)));  // the least normal double
  EXPECT_FALSE(short_dyadic(Rational(1, 3)));
  EXPECT_FALSE(short_dyadic(Rational(1, 10)));
  EXPECT_FALSE(short_dyadic(two53 + 1));
  EXPECT_FALSE(short_dyadic(Rational(mpz_class(1), mpz_class(1) << 1023)));  // subnormal: not taken
  EXPECT_FALSE(short_dyadic(Rational(0.1) + Rational(1, mpz_class(1) << 60)));  // 54+ bits
}
