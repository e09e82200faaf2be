// Tests of the exact input-assumption checks (BG 2020 Sec. 3.1 (a), (b), (c)).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "core/input_checks.hpp"

using namespace bguard;
using Q = Rational;

namespace {

Q q(const char* s) { return *parse_rational_string(s); }
Q q(double d) { return rational_from_double(d); }

struct C {
  std::vector<Vec2<Q>> poles;
  std::vector<Q> weights = {};
  Q t0 = 0, t1 = 1;
};

Vec2<Q> P(double x, double y) { return {q(x), q(y)}; }

CurveSet make(const std::vector<C>& cs) {
  CurveSet set;
  set.source = "test.json";
  for (std::size_t i = 0; i < cs.size(); ++i) {
    InputCurve c;
    c.id = "c" + std::to_string(i);
    c.poles = cs[i].poles;
    c.weights = cs[i].weights;
    c.t_start = cs[i].t0;
    c.t_end = cs[i].t1;
    set.curves.push_back(std::move(c));
  }
  return set;
}

std::string dump(const InputCheckResult& r) {
  std::string s;
  for (const auto& v : r.violations) s += std::string(to_string(v.kind)) + ": " + v.message + "\n";
  return s;
}

}  // namespace

// ------------------------------------------------------------------ (a)
TEST(InputChecks, RegularCubicIsOk) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 2), P(3, -1), P(4, 1)}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
  EXPECT_GE(r.stats.pieces, 1u);
}

TEST(InputChecks, CoincidentFirstControlPointsAreIrregularAtZero) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(0, 0), P(1, 1), P(2, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  const Violation& v = r.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::irregular);
  EXPECT_EQ(v.curve_a, 0);
  EXPECT_EQ(v.curve_b, -1);
  EXPECT_EQ(v.where, "at t = 0 (x = 0, y = 0)");
  EXPECT_NE(v.message.find("curve 0 (id \"c0\")"), std::string::npos) << v.message;
}

TEST(InputChecks, CoincidentLastControlPointsAreIrregularAtOne) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(2, 0), P(2, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::irregular);
  EXPECT_EQ(r.violations[0].where, "at t = 1 (x = 2, y = 0)");
}

TEST(InputChecks, InteriorCuspAtOneThird) {
  // Control vectors s0 = (1,0), s1 = (0,1), s2 = -4 (s0 + s1): the hodograph
  // (4/9 s0 + 4/9 s1 + 1/9 s2) vanishes exactly at t = 1/3.
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 0), P(1, 1), P(-3, -3)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::irregular);
  EXPECT_EQ(r.violations[0].where.rfind("at t = 1/3 (", 0), 0u) << r.violations[0].where;
}

TEST(InputChecks, HodographThroughZeroAtOneHalf) {
  // Hodograph 3[(1,1), (-1,0), (1,-1)] is (0,0) at t = 1/2.
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(0, 1), P(1, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::irregular);
  EXPECT_EQ(r.violations[0].where, "at t = 1/2 (x = 0.5, y = 0.75)");
}

TEST(InputChecks, InteriorCoincidentControlPointsStillRegular) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(1, 1), P(2, 0)}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
}

TEST(InputChecks, CropReportsParameterOfInputCurve) {
  // The cusp at t = 1/2 lies in the crop [1/4, 3/4] and is reported in the input parametrisation.
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(0, 1), P(1, 0)}, {}, q("1/4"), q("3/4")}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].where, "at t = 1/2 (x = 0.5, y = 0.75)");
  // Cropped away from the cusp: regular.
  EXPECT_TRUE(check_input_assumptions(make({{{P(0, 0), P(1, 1), P(0, 1), P(1, 0)}, {}, q("0"), q("2/5")}})).ok());
}

TEST(InputChecks, DegenerateLineIsIrregular) {
  const auto r = check_input_assumptions(make({{{P(1, 1), P(1, 1)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::irregular);
}

TEST(InputChecks, RationalCurves) {
  // Quarter circle (w1 = 1/sqrt 2 rounded; any positive weight is a conic arc) and a rational cubic.
  const auto ok = check_input_assumptions(make({
      {{P(1, 0), P(1, 1), P(0, 1)}, {q(1), q(0.70710678118654757), q(1)}},
      {{P(2, 0), P(3, 1), P(3, 2), P(2, 3)}, {q(1), q(5), q("1/7"), q(2)}},
  }));
  EXPECT_TRUE(ok.ok()) << dump(ok);
  // Both are certified regular by the interval hodograph (X'W - XW' in
  // Bernstein form of degree 2n - 1, no GMP operation): no exact fallback
  // in (a). The arc crossing test below still needs exact fallbacks.
  EXPECT_EQ(ok.stats.exact_fallbacks, 0u);
  // Rational with p0 == p1: c'(0) = n w1/w0 (p1 - p0) = 0.
  const auto irr = check_input_assumptions(make({{{P(0, 0), P(0, 0), P(1, 1)}, {q(1), q(3), q(1)}}}));
  ASSERT_EQ(irr.violations.size(), 1u) << dump(irr);
  EXPECT_EQ(irr.violations[0].kind, ViolationKind::irregular);
  EXPECT_EQ(irr.violations[0].where, "at t = 0 (x = 0, y = 0)");
  // Weights change the curve but not the cusp test of a polynomial with equal weights.
  const auto eq = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(0, 1), P(1, 0)}, {q(2), q(2), q(2), q(2)}}}));
  ASSERT_EQ(eq.violations.size(), 1u) << dump(eq);
  EXPECT_EQ(eq.violations[0].where, "at t = 1/2 (x = 0.5, y = 0.75)");
  // Weights (1, c, c^2, c^3) on the same poles reparametrise the curve by
  // t -> c t / (1 - t + c t): with c = 2 the cusp at 1/2 moves to t = 1/3,
  // a genuinely rational cusp that the interval hodograph cannot certify;
  // the exact decision locates it (Sturm bisection: 1/3 is not dyadic and
  // the square-free common factor is not linear).
  const auto mob = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(0, 1), P(1, 0)}, {q(1), q(2), q(4), q(8)}}}));
  ASSERT_EQ(mob.violations.size(), 1u) << dump(mob);
  EXPECT_EQ(mob.violations[0].kind, ViolationKind::irregular);
  EXPECT_EQ(mob.violations[0].where.rfind("near t = 0.333333333333333", 0), 0u) << mob.violations[0].where;
  // A rational arc crossing a line exactly.
  const auto cr = check_input_assumptions(make({
      {{P(1, 0), P(1, 1), P(0, 1)}, {q(1), q(3), q(1)}},
      {{P(0, 0), P(2, 2)}},
  }));
  ASSERT_EQ(cr.violations.size(), 1u) << dump(cr);
  EXPECT_EQ(cr.violations[0].kind, ViolationKind::intersection);
  EXPECT_TRUE(cr.violations[0].certified);
}

// ------------------------------------------------------------------ (b)
TEST(InputChecks, ZeroAngleCornerBothStarts) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 0), P(2, 1)}}, {{P(0, 0), P(2, 0), P(2, -1)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::zero_angle_corner);
  EXPECT_EQ(r.violations[0].curve_a, 0);
  EXPECT_EQ(r.violations[0].curve_b, 1);
  EXPECT_EQ(r.violations[0].where, "at shared endpoint (0, 0)");
}

TEST(InputChecks, ZeroAngleCornerEndMeetsStart) {
  // Curve 0 ends at the origin arriving in direction -x, so its outgoing direction there is +x.
  const auto r = check_input_assumptions(make({{{P(2, 1), P(1, 0), P(0, 0)}}, {{P(0, 0), P(3, 0), P(2, -1)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::zero_angle_corner);
  // Opposite sense (a C1 join, angle pi) is fine.
  const auto ok = check_input_assumptions(make({{{P(-2, 1), P(-1, 0), P(0, 0)}}, {{P(0, 0), P(3, 0), P(2, -1)}}}));
  EXPECT_TRUE(ok.ok()) << dump(ok);
}

TEST(InputChecks, ClosedCurveZeroAngleCorner) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(2, 0), P(1, 2), P(1, 0), P(0, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::zero_angle_corner);
  EXPECT_EQ(r.violations[0].curve_a, 0);
  EXPECT_EQ(r.violations[0].curve_b, 0);
  // A closed cubic loop with a 45 degree corner is fine.
  const auto ok = check_input_assumptions(make({{{P(0, 0), P(2, 0), P(2, 2), P(0, 0)}}}));
  EXPECT_TRUE(ok.ok()) << dump(ok);
}

TEST(InputChecks, C1JoinIsOk) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(2, 0)}}, {{P(2, 0), P(3, -1), P(4, 0)}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
}

TEST(InputChecks, TinyCornerOfOneE30DegreesIsOk) {
  // Tangents (1,0) and (1, 1.745e-32) at the origin (~1e-30 degrees), both
  // curves bending the same way, the second more: they meet only at the origin,
  // but the hull cones separate only ~2^-107 from the corner.
  const Q eps = q("1745/100000000000000000000000000000000000");
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 0), P(2, 1)}}, {{P(0, 0), {q(1), eps}, P(2, 2)}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
  EXPECT_GT(r.stats.pair_tests, 100u);  // ~110 levels of refinement at the corner
  // The same corner translated to (1/3, 1/3): the coordinates are no doubles,
  // so the interval filter cannot see the 1e-32 angle and exact fallbacks decide.
  const Q t = q("1/3");
  const auto tr = check_input_assumptions(make({{{{t, t}, {t + 1, t}, {t + 2, t + 1}}},
                                                {{{t, t}, {t + 1, t + eps}, {t + 2, t + 2}}}}));
  EXPECT_TRUE(tr.ok()) << dump(tr);
  EXPECT_GT(tr.stats.exact_fallbacks, 0u);
  // Bending towards each other instead, they cross ~2e-32 from the corner.
  const auto x = check_input_assumptions(make({{{P(0, 0), P(1, 0), P(2, 1)}}, {{P(0, 0), {q(1), eps}, P(2, 0)}}}));
  ASSERT_EQ(x.violations.size(), 1u) << dump(x);
  EXPECT_EQ(x.violations[0].kind, ViolationKind::intersection);
}

// ------------------------------------------------------------------ (c)
TEST(InputChecks, TransversalCrossing) {
  // The parabola (apex height 1) crosses the line y = 1/2 twice; one violation per curve pair.
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 2), P(2, 0)}}, {{P(0, 0.5), P(2, 0.5)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  const Violation& v = r.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::intersection);
  EXPECT_EQ(v.curve_a, 0);
  EXPECT_EQ(v.curve_b, 1);
  EXPECT_TRUE(v.certified);
  EXPECT_EQ(v.where.rfind("near (", 0), 0u);
}

TEST(InputChecks, TJunction) {
  // Curve 1 ends on the interior of curve 0 (at its t = 1/2, and at a non-dyadic t = 1/3).
  for (double x : {1.0, 2.0 / 3.0}) {
    const auto r = check_input_assumptions(make({{{P(0, 0), P(2, 0)}}, {{P(x, 1), P(x, 0)}}}));
    ASSERT_EQ(r.violations.size(), 1u) << dump(r);
    EXPECT_EQ(r.violations[0].kind, ViolationKind::intersection);
    EXPECT_EQ(r.violations[0].curve_a, 0);
    EXPECT_EQ(r.violations[0].curve_b, 1);
  }
}

TEST(InputChecks, TangentialTouchInInterior) {
  // The apex of the parabola touches the line y = 1 (at the dyadic parameter 1/2).
  const auto apex = check_input_assumptions(make({{{P(0, 0), P(1, 2), P(2, 0)}}, {{P(0, 1), P(2, 1)}}}));
  ASSERT_EQ(apex.violations.size(), 1u) << dump(apex);
  EXPECT_EQ(apex.violations[0].kind, ViolationKind::intersection);
  EXPECT_FALSE(apex.violations[0].certified);
  // y = x^2 touches y = 0 at the origin without crossing.
  const auto r = check_input_assumptions(make({{{P(-1, 1), P(0, -1), P(1, 1)}}, {{P(-1, 0), P(1, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::intersection);
  EXPECT_FALSE(r.violations[0].certified);
  EXPECT_NE(r.violations[0].message.find("could not certify separation"), std::string::npos);
}

TEST(InputChecks, SelfIntersectingLoop) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(3, 2), P(-2, 2), P(1, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::intersection);
  EXPECT_EQ(r.violations[0].curve_a, 0);
  EXPECT_EQ(r.violations[0].curve_b, 0);
  EXPECT_TRUE(r.violations[0].certified);
  EXPECT_NE(r.violations[0].message.find("intersects itself"), std::string::npos);
}

TEST(InputChecks, LensSharingBothEndpointsIsOk) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(2, 0)}}, {{P(0, 0), P(1, -1), P(2, 0)}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
}

TEST(InputChecks, NearTangentNeighboursAtDistance1em12AreOk) {
  const auto r = check_input_assumptions(make({{{P(-1, 1), P(0, -1), P(1, 1)}}, {{P(-1, -1e-12), P(1, -1e-12)}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
  // Two parallel straight segments 1e-12 apart.
  const auto s = check_input_assumptions(make({{{P(0, 0), P(1, 1)}}, {{P(0, 1e-12), P(1, 1 + 1e-12)}}}));
  EXPECT_TRUE(s.ok()) << dump(s);
}

TEST(InputChecks, DuplicateCurveIsReported) {
  const auto r = check_input_assumptions(make({{{P(0, 0), P(1, 1), P(2, 0)}}, {{P(0, 0), P(1, 1), P(2, 0)}}}));
  ASSERT_FALSE(r.ok());
  // Identical ends and tangents: (b) at both shared endpoints; the interior overlap under (c).
  std::size_t corners = 0, inter = 0;
  for (const auto& v : r.violations) (v.kind == ViolationKind::zero_angle_corner ? corners : inter) += 1;
  EXPECT_EQ(corners, 2u) << dump(r);
  EXPECT_EQ(inter, 1u) << dump(r);
}

TEST(InputChecks, MaxViolationsIsRespected) {
  std::vector<C> cs;
  for (int i = 0; i < 10; ++i) cs.push_back({{P(i, 0), P(i, 0), P(i + 0.5, 1)}});
  InputCheckOptions opt;
  opt.max_violations = 3;
  EXPECT_EQ(check_input_assumptions(make(cs), opt).violations.size(), 3u);
}

// ------------------------------------------------------------------ random instances
namespace {
/// A g x g grid network of cubic edges (x- resp. y-monotone, bulging by up to
/// 0.2) sharing the grid vertices, plus one x-monotone cubic inside each cell,
/// away from the cell boundary. 2g(g+1) + g^2 curves, all valid.
CurveSet random_instance(int g, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-0.2, 0.2), in(0.35, 0.65);
  std::vector<C> cs;
  for (int i = 0; i <= g; ++i)
    for (int j = 0; j <= g; ++j) {
      if (i < g) cs.push_back({{P(i, j), P(i + 1.0 / 3, j + off(rng)), P(i + 2.0 / 3, j + off(rng)), P(i + 1, j)}});
      if (j < g) cs.push_back({{P(i, j), P(i + off(rng), j + 1.0 / 3), P(i + off(rng), j + 2.0 / 3), P(i, j + 1)}});
    }
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      double xs[4] = {0.3, 0.4, 0.6, 0.7};
      cs.push_back({{P(i + xs[0], j + in(rng)), P(i + xs[1], j + in(rng)), P(i + xs[2], j + in(rng)),
                     P(i + xs[3], j + in(rng))}});
    }
  return make(cs);
}

double time_check(const CurveSet& set, InputCheckResult* out) {
  double best = 1e9;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    *out = check_input_assumptions(set);
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}
}  // namespace

/// Checks `set`, expects it valid and prints the time and counters.
static void expect_valid_and_report(const CurveSet& set) {
  InputCheckResult r;
  const double ms = time_check(set, &r);
  EXPECT_TRUE(r.ok()) << dump(r);
  std::printf("[ perf ] %zu curves: %.2f ms, pieces %zu, candidate pairs %zu, pair tests %zu, filter %zu, exact %zu\n",
              set.curves.size(), ms, r.stats.pieces, r.stats.candidate_pairs, r.stats.pair_tests,
              r.stats.filter_calls, r.stats.exact_fallbacks);
}

TEST(InputChecks, Random1000CurveInstanceIsOk) {
  const CurveSet set = random_instance(18, 1);
  ASSERT_EQ(set.curves.size(), 1008u);
  expect_valid_and_report(set);
}

TEST(InputChecks, Random10000CurveInstanceIsOk) { expect_valid_and_report(random_instance(57, 2)); }

TEST(InputChecks, ClosedCircleOfRationalArcsIsOk) {
  // Four exact quarter circles (weights 1, 1/sqrt(2) rounded: still conics)
  // around a non-double centre (shared vertices are no doubles), plus an S curve.
  const Q c = q("1/3"), w = q(0.70710678118654757);
  auto pt = [&](int x, int y) { return Vec2<Q>{c + x, c + y}; };
  const auto r = check_input_assumptions(make({
      {{pt(1, 0), pt(1, 1), pt(0, 1)}, {q(1), w, q(1)}},
      {{pt(0, 1), pt(-1, 1), pt(-1, 0)}, {q(1), w, q(1)}},
      {{pt(-1, 0), pt(-1, -1), pt(0, -1)}, {q(1), w, q(1)}},
      {{pt(0, -1), pt(1, -1), pt(1, 0)}, {q(1), w, q(1)}},
      {{P(3, 0), P(5, 3), P(4, -3), P(6, 0)}},  // x-monotone S curve
  }));
  EXPECT_TRUE(r.ok()) << dump(r);
  EXPECT_EQ(r.stats.pieces, 5u);  // each arc and the S curve (axis (5, -2)) are guardable as a whole
}

TEST(InputChecks, SymmetricLoopIsCertifiedSelfIntersection) {
  const auto r = check_input_assumptions(make({{{P(3, 0), P(6, 3), P(2, 3), P(5, 0)}}}));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].curve_a, 0);
  EXPECT_EQ(r.violations[0].curve_b, 0);
  EXPECT_TRUE(r.violations[0].certified);
}

TEST(InputChecks, ParallelCurvesFarBelowTheirLengthApartAreCertifiedDisjoint) {
  // Found by scripts/fuzz_mesh.py: a quadratic and its copy shifted up by
  // 3e-10 exactly. Certifying separation needs ~10^5 piece pairs per pair;
  // the old budget (2 * 10^5) called them intersecting.
  const Q e(3, 10000000000);
  const Vec2<Q> s(Q(0), e);
  const auto r = check_input_assumptions(make({{{P(0, 0), P(0.5, -0.25), P(1, 0.25)}},
                                               {{P(0, 0) + s, P(0.5, -0.25) + s, P(1, 0.25) + s}}}));
  EXPECT_TRUE(r.ok()) << dump(r);
  EXPECT_GT(r.stats.pair_tests, 200000u);
}

// ------------------------------------------------------------------ cache, local filter
namespace {

// Two cubics of openclipart's lemon-theme xcf.svg after the clean-up's splits:
// the same first three control points, so they start at a zero-angle corner
// with contact of order three -- the pair that made the clean-up's repeated
// checks take seconds (issue 13's corpus benchmark).
std::vector<C> third_order_contact() {
  return {{{P(99.548735491429994, 170.57135869785998), P(105.12985698100999, 171.90700679321998),
            P(109.29964412435, 173.69776476381998), P(111.12826764926, 169.57620698261999)}},
          {{P(99.548735491429994, 170.57135869785998), P(105.12985698100999, 171.90700679321998),
            P(109.29964412435, 173.69776476381998), P(108.29441310937999, 166.57520486316)}}};
}

// Violations of every kind, with clean pairs among them.
std::vector<C> mixed_set() {
  std::vector<C> cs = third_order_contact();
  cs.push_back({{P(0, 0), P(1, 2), P(2, 0)}});             // 2: crosses 3 twice
  cs.push_back({{P(0, 0.5), P(2, 0.5)}});                  // 3
  cs.push_back({{P(0, -1), P(2, -1)}});                    // 4: T-junction with 5
  cs.push_back({{P(1, -2), P(1, -1)}});                    // 5
  cs.push_back({{P(10, 0), P(11, 1), P(12, 0)}});          // 6: duplicate of 7
  cs.push_back({{P(10, 0), P(11, 1), P(12, 0)}});          // 7
  cs.push_back({{P(20, 0), P(21, 1), P(22, 0), P(23, 1)}});  // 8: clean
  cs.push_back({{P(20, 0.5), P(23, 2)}});                  // 9: clean, near 8
  return cs;
}

}  // namespace

TEST(InputChecks, CacheGivesTheUncachedAnswers) {
  const CurveSet set = make(mixed_set());
  InputCheckOptions plain;
  plain.max_violations = 1000;
  const InputCheckResult ref = check_input_assumptions(set, plain);
  // (b) at the contact corner and at both ends of the duplicate; (c) for the
  // crossing, the T-junction and the duplicate's overlap (budget).
  ASSERT_EQ(ref.violations.size(), 6u) << dump(ref);
  InputCheckCache cache;
  InputCheckOptions co = plain;
  co.cache = &cache;
  const InputCheckResult first = check_input_assumptions(set, co);
  EXPECT_EQ(dump(first), dump(ref));
  EXPECT_EQ(first.stats.cached_pairs, 0u);
  EXPECT_EQ(first.stats.pair_tests, ref.stats.pair_tests);
  // The second check of the same set tests no piece pair, and says the same.
  const InputCheckResult second = check_input_assumptions(set, co);
  EXPECT_EQ(dump(second), dump(ref));
  EXPECT_EQ(second.stats.pair_tests, 0u);
  EXPECT_EQ(second.stats.cached_pairs, second.stats.candidate_pairs);
  EXPECT_EQ(second.stats.candidate_pairs, ref.stats.candidate_pairs);
  // Curves reordered and one moved (the clean-up's next round): the answers
  // of an uncached check of that set, curve names and order included.
  std::vector<C> cs = mixed_set();
  std::swap(cs[2], cs[8]);
  cs[3].poles = {P(0, 3), P(2, 3)};  // no longer crosses the parabola
  const CurveSet moved = make(cs);
  const InputCheckResult ref2 = check_input_assumptions(moved, plain);
  ASSERT_EQ(ref2.violations.size(), 5u) << dump(ref2);
  EXPECT_EQ(dump(check_input_assumptions(moved, co)), dump(ref2));
  EXPECT_EQ(dump(check_input_assumptions(moved, co)), dump(ref2));
  // Other budgets clear the memo rather than reuse answers found under the old ones.
  InputCheckOptions other = co;
  other.max_pair_tests_per_pair = 1000;
  const InputCheckResult third = check_input_assumptions(set, other);
  EXPECT_EQ(third.stats.cached_pairs, 0u);
}

TEST(InputChecks, PairsWithFirstTestsOnlyThosePairs) {
  std::vector<C> cs = {{{P(0, 0), P(1, 2), P(2, 0)}}, {{P(0, 0.5), P(2, 0.5)}},  // 0, 1 cross
                       {{P(5, 0), P(6, 2), P(7, 0)}}, {{P(5, 0.5), P(7, 0.5)}}}; // 2, 3 cross
  InputCheckOptions co;
  co.pairs_with_first = 2;
  const InputCheckResult r = check_input_assumptions(make(cs), co);
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].curve_a, 0);
  EXPECT_EQ(r.violations[0].curve_b, 1);
  EXPECT_EQ(check_input_assumptions(make(cs)).violations.size(), 2u);
}

TEST(InputChecks, LocalFrameFilterDecidesDeepPieces) {
  // Near the corner the pieces become smaller than an ulp of the absolute
  // coordinates (~1.4e-14 here): the absolute interval filter cannot decide
  // them, the filter in the pieces' own frame mostly can. The answer is the
  // zero-angle corner alone (no crossing away from it).
  const InputCheckResult r = check_input_assumptions(make(third_order_contact()));
  ASSERT_EQ(r.violations.size(), 1u) << dump(r);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::zero_angle_corner);
  EXPECT_EQ(r.violations[0].where, "at shared endpoint (99.54873549143, 170.57135869785998)");
  // The same subdivision as with the absolute filter alone (9,365 piece
  // pairs), but 2 exact (GMP) evaluations instead of 7,494.
  EXPECT_EQ(r.stats.pair_tests, 9365u);
  EXPECT_EQ(r.stats.exact_fallbacks, 2u);
}
