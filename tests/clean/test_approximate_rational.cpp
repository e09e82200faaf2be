// Clean-up step 0 (clean/approximate_rational.hpp, bguard clean --rational
// approximate): rational arcs replaced by cubic chains. Checked against
// oracles that do not use the step's bound: exact end points and tangents of
// the circle (tangent perpendicular to the radius), |R(t) - P(t)| at 64 exact
// parameters per piece, the distance of sampled chain points from the true
// circle, the exact BG Sec. 3.1 check of the output and the verifier's
// certificate of its exact (and float) mesh.
#include <gtest/gtest.h>

#include <algorithm>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/pipeline.hpp"
#include "clean/approximate_rational.hpp"
#include "clean/clean.hpp"
#include "clean/curve_ops.hpp"
#include "core/bezier.hpp"
#include "core/curve_io.hpp"
#include "core/input_checks.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::clean;
using Q = Rational;
using P2 = Vec2<Q>;

namespace {

Q q(const char* s) { return *parse_rational_string(s); }
Q pow2(int k) { return k >= 0 ? Q(mpz_class(1) << k) : Q(mpz_class(1), mpz_class(1) << -k); }

InputCurve curve(std::vector<P2> poles, std::vector<Q> weights, std::string id) {
  InputCurve c;
  c.poles = std::move(poles);
  c.weights = std::move(weights);
  c.id = std::move(id);
  return c;
}

/// Counter-clockwise quarter k of the circle of radius r about c: poles
/// c + e_k, c + e_k + e_{k+1}, c + e_{k+1}, weights 1, 1/2, 1/2 (the SVG
/// import's form, docs/formats.md "Arcs": exactly the circle, w1^2 / (w0 w2)
/// = 1/2 = cos^2(pi/4)).
InputCurve quarter(const P2& c, long r, int k, const std::string& id) {
  const P2 e[4] = {P2(Q(r), Q(0)), P2(Q(0), Q(r)), P2(Q(-r), Q(0)), P2(Q(0), Q(-r))};
  return curve({c + e[k % 4], c + e[k % 4] + e[(k + 1) % 4], c + e[(k + 1) % 4]}, {Q(1), q("1/2"), q("1/2")}, id);
}

CurveSet circle_set(const P2& c, long r) {
  CurveSet s;
  s.source = "circle.json";
  s.format = "bguard-curves";
  s.domain = DomainMode::closed;
  for (int k = 0; k < 4; ++k) s.curves.push_back(quarter(c, r, k, "q" + std::to_string(k)));
  return s;
}

CleanOptions approximate(double rel = 1.0 / (1 << 20)) {
  CleanOptions o;
  o.rational = RationalMode::approximate;
  o.relative_tolerance = rel;
  return o;
}

/// The independent sample check: |R(t) - P(s)|^2 <= tol^2 at s = j/63,
/// t = t_k + s (t_{k+1} - t_k), R evaluated by homogeneous de Casteljau at
/// t on the whole curve (not on the bisected piece the bound used).
void expect_samples_within(const HomogeneousCurve& h, const CubicChain& ch, const Q& tol) {
  const Q tol2 = tol * tol;
  for (std::size_t k = 0; k < ch.pieces.size(); ++k)
    for (int j = 0; j < 64; ++j) {
      const Q s(j, 63);
      const Q t = ch.breaks[k] + s * (ch.breaks[k + 1] - ch.breaks[k]);
      const P2 d = point_at(h, t) - evaluate(ch.pieces[k], s);
      ASSERT_LE(dot(d, d), tol2) << "piece " << k << " at s = " << j << "/63";
    }
}

/// The chain's structure: breaks 0 < ... < 1, every piece a cubic whose
/// ends are R at its breaks exactly (hence consecutive pieces share ends).
void expect_chain_on_curve(const HomogeneousCurve& h, const CubicChain& ch) {
  ASSERT_TRUE(ch.ok);
  ASSERT_EQ(ch.breaks.size(), ch.pieces.size() + 1);
  EXPECT_EQ(ch.breaks.front(), 0);
  EXPECT_EQ(ch.breaks.back(), 1);
  for (std::size_t k = 0; k < ch.pieces.size(); ++k) {
    EXPECT_LT(ch.breaks[k], ch.breaks[k + 1]);
    ASSERT_EQ(ch.pieces[k].size(), 4u);
    EXPECT_EQ(ch.pieces[k][0], point_at(h, ch.breaks[k]));
    EXPECT_EQ(ch.pieces[k][3], point_at(h, ch.breaks[k + 1]));
  }
  EXPECT_EQ(ch.pieces.front()[0], first_point(h));
  EXPECT_EQ(ch.pieces.back()[3], last_point(h));
}

std::size_t count(const CleanResult& r, const std::string& kind) {
  const auto it = r.counts.find(kind);
  return it == r.counts.end() ? 0 : it->second;
}

/// Meshes s (polynomial: BG) on backend B and returns whether the verifier certifies it.
template <class B>
bool meshes_and_certified(const CurveSet& s, bool required) {
  PipelineOptions opt;
  opt.construction = ConstructionId::bg;
  const auto res = run_pipeline<B>(s, opt);
  if (!res.ok) {
    EXPECT_FALSE(required) << B::name << ": " << step_name(res.failed_step) << ": " << res.reason;
    EXPECT_NE(res.failed_step, Step::input) << "the cleaned input passes Sec. 3.1: " << res.reason;
    return false;
  }
  verify::VerifyOptions vo;
  vo.quality = false;
  if (!std::is_same_v<B, ExactBackend>) vo.conformance = verify::ConformanceMode::rounded;
  const auto rep = verify::verify_mesh(exact_copy(res.mesh), s, vo);
  EXPECT_TRUE(rep.certified()) << B::name << ": " << rep.summary();
  EXPECT_EQ(rep.regular, res.mesh.triangles.size());
  return rep.certified();
}

}  // namespace

TEST(ApproximateRational, HermiteCubicMatchesEndsAndDerivatives) {
  // Quarter circle (1,0) -> (0,1), weights 1, 1/2, 1/2: R'(0) = 2 (w1/w0)(p1 - p0) = (0, 1),
  // R'(1) = 2 (w1/w2)(p2 - p1) = (-2, 0).
  const HomogeneousCurve h = homogeneous(quarter(P2(Q(0), Q(0)), 1, 0, "q"));
  const Poly<Q> c = hermite_cubic(h);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0], P2(Q(1), Q(0)));
  EXPECT_EQ(c[3], P2(Q(0), Q(1)));
  EXPECT_EQ(c[1], P2(Q(1), q("1/3")));   // P0 + R'(0)/3
  EXPECT_EQ(c[2], P2(q("2/3"), Q(1)));   // P3 - R'(1)/3
  // D = N - w P in degree 5, expanded in monomials and converted to
  // Bernstein form by hand (b_k = sum_{i<=k} C(k,i)/C(5,i) a_i): coefficients
  // 0, 0, (1/20, -1/20), (1/20, 0), 0, 0; min weight 1/2, so
  // B^2 = (2/400) / (1/4) = 1/50 (B = 0.141; the true largest distance is 0.056).
  EXPECT_EQ(squared_approximation_bound(h, c), q("1/50"));
  // A polynomial curve given with unit weights is its own Hermite cubic: bound 0.
  InputCurve cub = curve({P2(Q(0), Q(0)), P2(Q(1), Q(2)), P2(Q(3), Q(2)), P2(Q(4), Q(0))}, {Q(1), Q(1), Q(1), Q(1)}, "c");
  const HomogeneousCurve hc = homogeneous(cub);
  EXPECT_EQ(hermite_cubic(hc), cub.poles);
  EXPECT_EQ(squared_approximation_bound(hc, cub.poles), 0);
}

TEST(ApproximateRational, QuarterCircleChainIsExactAtEndsTangentAndWithinTolerance) {
  const P2 C(Q(0), Q(0));
  const HomogeneousCurve h = homogeneous(quarter(C, 1, 0, "q"));
  const Q tol = pow2(-20);  // 2^-20 of the quarter's size 1
  const CubicChain ch = approximate_by_cubics(h, tol);
  expect_chain_on_curve(h, ch);
  EXPECT_LE(ch.bound_squared, tol * tol);
  // The piece count at 2^-20 (regression value of the adaptive bisection:
  // the h^4 error of Hermite interpolation, uneven because the weights
  // 1, 1/2, 1/2 run the parameter faster near t = 1).
  EXPECT_EQ(ch.pieces.size(), 29u);
  EXPECT_EQ(ch.depth, 5);
  for (const Poly<Q>& p : ch.pieces) {
    // Tangent directions: at a circle point X the tangent is perpendicular
    // to X - C, counter-clockwise; P1 - P0 and P3 - P2 must be exactly that.
    EXPECT_EQ(dot(P2(p[1] - p[0]), P2(p[0] - C)), 0);
    EXPECT_GT(cross(P2(p[0] - C), P2(p[1] - p[0])), 0);
    EXPECT_EQ(dot(P2(p[3] - p[2]), P2(p[3] - C)), 0);
    EXPECT_GT(cross(P2(p[3] - C), P2(p[3] - p[2])), 0);
    // Every end point is on the circle exactly.
    EXPECT_EQ(dot(P2(p[0] - C), P2(p[0] - C)), 1);
  }
  expect_samples_within(h, ch, tol);
  // Sampled chain points are within tol of the true circle: (1 - tol)^2 <= |P|^2 <= (1 + tol)^2.
  for (const Poly<Q>& p : ch.pieces)
    for (int j = 0; j <= 63; ++j) {
      const P2 x = evaluate(p, Q(j, 63));
      const Q r2 = dot(x, x);
      EXPECT_LE(r2, (1 + tol) * (1 + tol));
      EXPECT_GE(r2, (1 - tol) * (1 - tol));
    }
}

TEST(ApproximateRational, NoChainIsCoarserThanNeeded) {
  // Every pair of sibling pieces was bisected because their parent's bound
  // failed: the bisection stops as soon as the bound holds.
  const HomogeneousCurve h = homogeneous(quarter(P2(Q(0), Q(0)), 1, 0, "q"));
  const Q tol = pow2(-20);
  const CubicChain ch = approximate_by_cubics(h, tol);
  ASSERT_TRUE(ch.ok);
  for (std::size_t k = 0; k + 1 < ch.pieces.size(); ++k) {
    const Q len = ch.breaks[k + 1] - ch.breaks[k];
    // A left child: its start is a multiple of twice its length, and its sibling has its length.
    const Q start_over = ch.breaks[k] / (2 * len);
    if (start_over.get_den() != 1 || ch.breaks[k + 2] - ch.breaks[k + 1] != len) continue;
    const HomogeneousCurve parent = restrict_to(h, ch.breaks[k], ch.breaks[k + 2]);
    EXPECT_GT(squared_approximation_bound(parent, hermite_cubic(parent)), tol * tol) << "pieces " << k << ", " << k + 1;
  }
}

TEST(ApproximateRational, IntegralPathAgreesWithTheRationalDefinitions) {
  // approximate_by_cubics() works on integers; every piece must be
  // hermite_cubic() of the exact sub-curve (restrict_to, rational de
  // Casteljau) and the chain's bound the largest squared_approximation_bound()
  // of them, exactly.
  const InputCurve arcs[] = {
      quarter(P2(q("1/3"), q("-7/5")), 3, 1, "q"),
      curve({P2(Q(0), Q(0)), P2(Q(2), Q(3)), P2(Q(5), Q(1))}, {Q(1), q("1/4"), Q(1)}, "ge"),
      curve({P2(Q(0), Q(0)), P2(q("1/2"), Q(2)), P2(Q(2), Q(2)), P2(Q(3), Q(0))}, {Q(2), q("1/3"), Q(5), Q(1)}, "cubic")};
  for (const InputCurve& c : arcs) {
    SCOPED_TRACE(c.id);
    const HomogeneousCurve h = homogeneous(c);
    const Q tol = pow2(-16) * box_size(h);
    const CubicChain ch = approximate_by_cubics(h, tol);
    expect_chain_on_curve(h, ch);
    EXPECT_GT(ch.pieces.size(), 1u);
    Q worst = 0;
    for (std::size_t k = 0; k < ch.pieces.size(); ++k) {
      const HomogeneousCurve sub = restrict_to(h, ch.breaks[k], ch.breaks[k + 1]);
      EXPECT_EQ(ch.pieces[k], hermite_cubic(sub)) << "piece " << k;
      const Q b2 = squared_approximation_bound(sub, ch.pieces[k]);
      EXPECT_LE(b2, tol * tol);
      worst = std::max(worst, b2);
    }
    EXPECT_EQ(ch.bound_squared, worst);
    expect_samples_within(h, ch, tol);
  }
}

TEST(ApproximateRational, TighterToleranceGivesMorePieces) {
  const HomogeneousCurve h = homogeneous(quarter(P2(Q(0), Q(0)), 1, 0, "q"));
  std::size_t last = 0;
  std::vector<std::size_t> counts;
  for (int e : {6, 10, 14, 20, 26, 32}) {
    const CubicChain ch = approximate_by_cubics(h, pow2(-e));
    ASSERT_TRUE(ch.ok) << "2^-" << e;
    EXPECT_LE(ch.bound_squared, pow2(-2 * e));
    EXPECT_GE(ch.pieces.size(), last) << "2^-" << e;
    last = ch.pieces.size();
    counts.push_back(last);
  }
  EXPECT_LT(counts.front(), counts.back());
  // The h^4 rate: 2^-12 less tolerance needs about 2^3 = 8 times the pieces.
  EXPECT_GE(counts.back(), 4 * counts[3]);
}

TEST(ApproximateRational, EllipseArcsWithinTolerance) {
  // An axis-aligned quarter ellipse (an affine image of the quarter circle)
  // and a general elliptic arc (w1^2 / (w0 w2) = 1/16 < 1: an ellipse).
  const InputCurve qe = curve({P2(Q(3), Q(0)), P2(Q(3), Q(1)), P2(Q(0), Q(1))}, {Q(1), q("1/2"), q("1/2")}, "qe");
  const InputCurve ge = curve({P2(Q(0), Q(0)), P2(Q(2), Q(3)), P2(Q(5), Q(1))}, {Q(1), q("1/4"), Q(1)}, "ge");
  for (const InputCurve& c : {qe, ge}) {
    SCOPED_TRACE(c.id);
    const HomogeneousCurve h = homogeneous(c);
    const Q tol = pow2(-20) * box_size(h);
    const CubicChain ch = approximate_by_cubics(h, tol);
    expect_chain_on_curve(h, ch);
    EXPECT_LE(ch.bound_squared, tol * tol);
    expect_samples_within(h, ch, tol);
    // Tangents parallel to R's at every break (R' direction from the exact
    // sub-curve's first / last control vectors).
    for (std::size_t k = 0; k < ch.pieces.size(); ++k) {
      const Poly<Q> sub = euclidean_points(restrict_to(h, ch.breaks[k], ch.breaks[k + 1]));
      const Poly<Q>& p = ch.pieces[k];
      EXPECT_EQ(cross(P2(p[1] - p[0]), P2(sub[1] - sub[0])), 0);
      EXPECT_GT(dot(P2(p[1] - p[0]), P2(sub[1] - sub[0])), 0);
      EXPECT_EQ(cross(P2(p[3] - p[2]), P2(sub[2] - sub[1])), 0);
      EXPECT_GT(dot(P2(p[3] - p[2]), P2(sub[2] - sub[1])), 0);
    }
  }
  // A cropped curve (t in [1/4, 3/4]) is approximated over its crop.
  InputCurve cropped = ge;
  cropped.t_start = q("1/4");
  cropped.t_end = q("3/4");
  const HomogeneousCurve hc = restricted(cropped);
  const CubicChain ch = approximate_by_cubics(hc, pow2(-20));
  expect_chain_on_curve(hc, ch);
  EXPECT_EQ(ch.pieces.front()[0], point_at(homogeneous(ge), q("1/4")));
  EXPECT_EQ(ch.pieces.back()[3], point_at(homogeneous(ge), q("3/4")));
}

TEST(ApproximateRational, DepthCapRejects) {
  const HomogeneousCurve h = homogeneous(quarter(P2(Q(0), Q(0)), 1, 0, "q"));
  EXPECT_FALSE(approximate_by_cubics(h, pow2(-40), 2).ok);
  EXPECT_TRUE(approximate_by_cubics(h, pow2(-4), 2).ok);
  // In the clean-up: every arc rejected and logged, nothing left.
  CleanOptions o = approximate(1.0 / (1ll << 40));
  o.approximation_max_depth = 2;
  const CurveSet in = circle_set(P2(Q(0), Q(0)), 1);
  const CleanResult r = clean_curves(in, find_input_loops(in), {FillRule::nonzero}, o);
  EXPECT_EQ(count(r, "rational_approximation_rejected"), 4u);
  EXPECT_EQ(count(r, "rational_approximated"), 0u);
  for (const Change& c : r.log) {
    EXPECT_EQ(c.step, "approximate");
    EXPECT_TRUE(c.rejected);
    EXPECT_NE(c.reason.find("2^-2"), std::string::npos) << c.reason;
  }
  EXPECT_TRUE(r.set.curves.empty());
}

TEST(ApproximateRational, CircleCleanedToPolynomialCertifiedAndMeshed) {
  const P2 C(Q(3), Q(4));
  const long radius = 2;
  const CurveSet in = circle_set(C, radius);
  ASSERT_TRUE(check_input_assumptions(in).ok());
  const CleanResult r = clean_curves(in, find_input_loops(in), {FillRule::nonzero}, approximate());
  ASSERT_TRUE(r.passes_after);
  EXPECT_TRUE(check_input_assumptions(r.set).ok()) << "the output passes the exact Sec. 3.1 check";
  EXPECT_EQ(count(r, "rational_approximated"), 4u);
  // Nothing else to clean: the chains cross nothing and make no zero-angle
  // corner; step 6 writes each quarter's chain as doubles (one entry each).
  EXPECT_EQ(count(r, "rounded_to_double"), 4u);
  EXPECT_EQ(r.log.size(), 8u);
  for (const auto& c : r.set.curves)
    for (const auto& p : c.poles)
      for (const Q& x : {p.x, p.y}) EXPECT_TRUE(exact_double(x)) << "step 6: every control point a double";
  // The tolerance: 2^-20 of the size 4 (the circle's box).
  const Q tol = pow2(-20) * 4;
  std::size_t pieces = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Change& c = r.log[i];
    EXPECT_EQ(c.step, "approximate");
    EXPECT_EQ(c.curve, long(i));
    EXPECT_EQ(c.id, "q" + std::to_string(i));
    EXPECT_FALSE(c.rejected);
    ASSERT_TRUE(c.displacement.has_value());
    EXPECT_GT(*c.displacement, 0);
    EXPECT_LE(rational_from_double(*c.displacement), tol);
    // The reason names the number of pieces: the same as an approximation of the quarter alone.
    const CubicChain ch = approximate_by_cubics(homogeneous(in.curves[i]), tol);
    EXPECT_NE(c.reason.find("replaced by " + std::to_string(ch.pieces.size()) + " polynomial cubic"), std::string::npos)
        << c.reason;
    // tol / radius = 2^-19: 24 cubics per quarter (the same for each: the
    // construction and the bound are invariant under rotations and translations).
    EXPECT_EQ(ch.pieces.size(), 24u);
    pieces += ch.pieces.size();
  }
  // Every output curve is a polynomial cubic; in order they form the closed
  // chain through the input's end points, exactly; chain points are within
  // tol of the true circle.
  ASSERT_EQ(r.set.curves.size(), pieces);
  std::size_t at_input_ends = 0;
  for (std::size_t k = 0; k < r.set.curves.size(); ++k) {
    const InputCurve& c = r.set.curves[k];
    EXPECT_TRUE(c.weights.empty());
    EXPECT_TRUE(c.is_polynomial());
    ASSERT_EQ(c.degree(), 3u);
    EXPECT_EQ(c.poles.back(), r.set.curves[(k + 1) % r.set.curves.size()].poles.front());
    for (const auto& e : in.curves) at_input_ends += c.poles.front() == e.poles.front();
    for (int j = 0; j < 64; ++j) {
      const P2 x = evaluate(c.poles, Q(j, 63)) - C;
      EXPECT_LE(dot(x, x), (radius + tol) * (radius + tol));
      EXPECT_GE(dot(x, x), (radius - tol) * (radius - tol));
    }
  }
  EXPECT_EQ(at_input_ends, 4u);
  EXPECT_EQ(r.set.curves.front().poles.front(), in.curves.front().poles.front());
  EXPECT_TRUE(meshes_and_certified<ExactBackend>(r.set, true));
  EXPECT_TRUE(meshes_and_certified<FloatBackend>(r.set, true));  // float too (rounded conformance)
}

TEST(ApproximateRational, CircleAndEllipseWithLinesCleanedAndMeshed) {
  // A closed domain: a square with a circular hole (four quarter arcs,
  // clockwise) and an elliptic feature arc inside the square: the lines
  // stay, the arcs become cubic chains, and the mesh is certified.
  CurveSet s;
  s.source = "mixed.json";
  s.format = "bguard-curves";
  s.domain = DomainMode::closed;
  const P2 sq[4] = {P2(Q(0), Q(0)), P2(Q(10), Q(0)), P2(Q(10), Q(10)), P2(Q(0), Q(10))};
  for (int k = 0; k < 4; ++k) s.curves.push_back(curve({sq[k], sq[(k + 1) % 4]}, {}, "side" + std::to_string(k)));
  for (int k = 3; k >= 0; --k) {
    InputCurve a = quarter(P2(Q(3), Q(3)), 1, k, "hole" + std::to_string(k));
    std::reverse(a.poles.begin(), a.poles.end());
    std::reverse(a.weights.begin(), a.weights.end());
    s.curves.push_back(a);
  }
  InputCurve e = curve({P2(Q(5), Q(5)), P2(Q(7), Q(9)), P2(Q(9), Q(6))}, {Q(1), q("1/3"), Q(2)}, "ellipse");
  e.role = CurveRole::feature;
  s.curves.push_back(e);
  ASSERT_TRUE(check_input_assumptions(s).ok());
  const CleanResult r = clean_curves(s, find_input_loops(s), {FillRule::nonzero}, approximate());
  ASSERT_TRUE(r.passes_after);
  EXPECT_EQ(count(r, "rational_approximated"), 5u);
  EXPECT_EQ(count(r, "rounded_to_double"), 5u) << "step 6: the five chains written as doubles, the lines as they are";
  EXPECT_EQ(r.log.size(), 10u);
  std::size_t lines = 0, features = 0;
  for (const auto& c : r.set.curves) {
    EXPECT_TRUE(c.weights.empty());
    lines += c.degree() == 1;
    features += c.role == CurveRole::feature;
    if (c.role == CurveRole::feature) EXPECT_EQ(c.id.rfind("ellipse/", 0), 0u) << c.id;
  }
  EXPECT_EQ(lines, 4u);
  EXPECT_GE(features, 1u);
  EXPECT_TRUE(meshes_and_certified<ExactBackend>(r.set, true));
  EXPECT_TRUE(meshes_and_certified<FloatBackend>(r.set, true));  // float too (rounded conformance)
}

TEST(ApproximateRational, StraightRationalCurveBecomesItsSegment) {
  // A rational quadratic on a line, monotone: the trace is the segment, so
  // it becomes that line exactly (bound 0); a triangle closes the domain.
  CurveSet s;
  s.source = "straight.json";
  s.format = "bguard-curves";
  s.domain = DomainMode::closed;
  s.curves = {curve({P2(Q(0), Q(0)), P2(Q(1), Q(0)), P2(Q(4), Q(0))}, {Q(1), Q(3), q("1/2")}, "straight"),
              curve({P2(Q(4), Q(0)), P2(Q(0), Q(3))}, {}, "b"), curve({P2(Q(0), Q(3)), P2(Q(0), Q(0))}, {}, "c")};
  const CleanResult r = clean_curves(s, find_input_loops(s), {FillRule::nonzero}, approximate());
  ASSERT_TRUE(r.passes_after);
  EXPECT_EQ(count(r, "rational_approximated"), 1u);
  ASSERT_EQ(r.log.size(), 1u);
  EXPECT_EQ(*r.log[0].displacement, 0.0);
  ASSERT_EQ(r.set.curves.size(), 3u);
  EXPECT_EQ(r.set.curves[0].poles, (std::vector<P2>{P2(Q(0), Q(0)), P2(Q(4), Q(0))}));
  EXPECT_TRUE(r.set.curves[0].weights.empty());
  EXPECT_EQ(r.set.curves[0].id, "straight/1");
}

TEST(ApproximateRational, KeepLeavesRationalCurvesUntouched) {
  const CurveSet in = circle_set(P2(Q(0), Q(0)), 5);
  const CleanResult keep = clean_curves(in, find_input_loops(in), {FillRule::nonzero});
  EXPECT_TRUE(keep.log.empty());
  EXPECT_EQ(curves_to_json(keep.set), curves_to_json(in));
  CleanOptions o;
  o.rational = RationalMode::keep;
  EXPECT_EQ(curves_to_json(clean_curves(in, find_input_loops(in), {FillRule::nonzero}, o).set), curves_to_json(in));
  // A polynomial input is the same under both modes.
  CurveSet poly = in;
  for (auto& c : poly.curves) c.weights.clear();
  const CleanResult a = clean_curves(poly, find_input_loops(poly), {FillRule::nonzero}, approximate());
  EXPECT_TRUE(a.log.empty());
  EXPECT_EQ(curves_to_json(a.set), curves_to_json(poly));
}
