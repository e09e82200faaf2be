// bguard clean (clean/): for each defect kind a small configuration where the
// clean-up finds it and repairs or rejects it, with exact expected curves,
// and the output passes the exact BG Sec. 3.1 check; a clean file comes back
// unchanged; overlapping closed contours union to the expected loops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "clean/clean.hpp"
#include "clean/curve_ops.hpp"
#include "clean/intersections.hpp"
#include "core/curve_io.hpp"
#include "core/input_checks.hpp"
#include "core/loop_area.hpp"

using namespace bguard;
using namespace bguard::clean;
using Q = Rational;

namespace {

Q q(const char* s) { return *parse_rational_string(s); }
Vec2<Q> P(long x, long y) { return {Q(x), Q(y)}; }
Vec2<Q> S(const char* x, const char* y) { return {q(x), q(y)}; }

InputCurve curve(std::vector<Vec2<Q>> poles, std::vector<Q> weights = {}, std::string id = "") {
  InputCurve c;
  c.poles = std::move(poles);
  c.weights = std::move(weights);
  c.id = std::move(id);
  return c;
}

CurveSet make(std::vector<InputCurve> cs, DomainMode d = DomainMode::auto_detect) {
  CurveSet s;
  s.source = "test.json";
  s.format = "bguard-curves";
  s.domain = d;
  for (std::size_t i = 0; i < cs.size(); ++i)
    if (cs[i].id.empty()) cs[i].id = "c" + std::to_string(i);
  s.curves = std::move(cs);
  return s;
}

CleanResult run(const CurveSet& s, FillRule rule = FillRule::nonzero) {
  const CleanResult r = clean_curves(s, find_input_loops(s), {rule});
  EXPECT_TRUE(r.passes_after);
  EXPECT_TRUE(check_input_assumptions(r.set).ok()) << "the output passes the exact Sec. 3.1 check";
  return r;
}

std::size_t count(const CleanResult& r, const std::string& kind) {
  auto it = r.counts.find(kind);
  return it == r.counts.end() ? 0 : it->second;
}

/// A straight segment as its unordered pair of end points.
using Seg = std::pair<Vec2<Q>, Vec2<Q>>;
Seg seg(Vec2<Q> a, Vec2<Q> b) { return b < a ? Seg{b, a} : Seg{a, b}; }
std::set<Seg> segments(const CurveSet& s) {
  std::set<Seg> out;
  for (const auto& c : s.curves) {
    EXPECT_EQ(c.degree(), 1u);
    out.insert(seg(c.poles.front(), c.poles.back()));
  }
  return out;
}

/// Counter-clockwise square as four lines.
std::vector<InputCurve> square(long x0, long y0, long x1, long y1, const std::string& name) {
  return {curve({P(x0, y0), P(x1, y0)}, {}, name + ".0"), curve({P(x1, y0), P(x1, y1)}, {}, name + ".1"),
          curve({P(x1, y1), P(x0, y1)}, {}, name + ".2"), curve({P(x0, y1), P(x0, y0)}, {}, name + ".3")};
}

/// Counter-clockwise circle of radius r about (cx, cy): four rational
/// quarter arcs, weights 1, 1/2, 1/2 (docs/formats.md "Arcs").
std::vector<InputCurve> circle(long cx, long cy, long r, const std::string& name) {
  const Vec2<Q> c = P(cx, cy);
  const Vec2<Q> e[4] = {P(r, 0), P(0, r), P(-r, 0), P(0, -r)};
  std::vector<InputCurve> out;
  for (int k = 0; k < 4; ++k) {
    const Vec2<Q> a = c + e[k], b = c + e[(k + 1) % 4], m = c + e[k] + e[(k + 1) % 4];
    out.push_back(curve({a, m, b}, {Q(1), q("1/2"), q("1/2")}, name + "." + std::to_string(k)));
  }
  return out;
}

Q loop_area(const CurveSet& s) {
  Q a = 0;
  for (const auto& c : s.curves) a += integral_x_dy(c.poles);
  return a;
}

}  // namespace

TEST(CleanDegenerate, PointCurveDropped) {
  auto cs = square(0, 0, 1, 1, "sq");
  cs.insert(cs.begin() + 2, curve({P(1, 1), P(1, 1), P(1, 1)}, {}, "dot"));
  const CurveSet in = make(cs);
  EXPECT_FALSE(check_input_assumptions(in).ok());
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "point_curve_dropped"), 1u);
  ASSERT_EQ(r.log.front().curve, 2);
  EXPECT_EQ(r.log.front().id, "dot");
  EXPECT_EQ(segments(r.set), segments(make(square(0, 0, 1, 1, "sq"))));
}

TEST(CleanIrregular, RepeatedPoleOfAStraightQuadraticBecomesALine) {
  // TrueType-like: the off-curve point repeats the start; the trace is the segment.
  auto cs = square(0, 0, 2, 2, "sq");
  cs[1] = curve({P(2, 0), P(2, 0), P(2, 2)}, {}, "rep");
  const CurveSet in = make(cs);
  const auto v = check_input_assumptions(in).violations;
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::irregular);
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "irregular_straightened"), 1u);
  EXPECT_EQ(r.log.front().curve, 1);
  EXPECT_EQ(*r.log.front().displacement, 0.0);
  EXPECT_EQ(segments(r.set), segments(make(square(0, 0, 2, 2, "sq"))));
}

TEST(CleanIrregular, RepeatedEndPoleOfACubicCutByAChord) {
  const InputCurve c = curve({P(0, 0), P(0, 0), P(1, 1), P(2, 0)}, {}, "cub");
  const CurveSet in = make({c}, DomainMode::bbox);
  const auto sp = singular_parameters(c);
  ASSERT_EQ(sp.size(), 1u);
  EXPECT_TRUE(sp[0].exact);
  EXPECT_EQ(sp[0].lo, 0);
  const CleanResult r = clean_curves(in, {}, {});  // default tolerance 2^-20 of the size 2
  ASSERT_TRUE(r.passes_after);
  EXPECT_EQ(count(r, "irregular_chord"), 1u);
  ASSERT_EQ(r.set.curves.size(), 2u);
  // The sub-curve on [0, s] has control points 0, 0, s^2 (1, 1), c(s) =
  // (3s^2 - s^3, 3s^2 - 3s^3); its chord deviation is that of s^2 (1, 1):
  // 2 s^3 / |(3 - s, 3 - 3s)|. Within 2^-19 for s = 1/64 (1.8e-6), not for
  // s = 1/32 (1.5e-5): the chord spans [0, 1/64].
  const HomogeneousCurve h = restricted(c);
  const Q s(1, 64);
  EXPECT_EQ(r.set.curves[0].poles, (Poly<Q>{P(0, 0), point_at(h, s)}));
  EXPECT_EQ(point_at(h, s), (Vec2<Q>{Q(3 * 64 - 1, 64 * 64 * 64), Q(3 * 64 - 3, 64 * 64 * 64)}));
  EXPECT_EQ(r.set.curves[1].poles, euclidean_points(restrict_to(h, s, Q(1))));
  EXPECT_LE(*r.log.front().displacement, 2.0 / (1 << 20));
  EXPECT_GT(*r.log.front().displacement, 1.7e-6);
}

TEST(CleanIrregular, InteriorCuspCutByAChord) {
  // c'(1/2) = 0: a cusp.
  const InputCurve c = curve({P(0, 0), P(1, 1), P(0, 1), P(1, 0)}, {}, "cusp");
  const auto sp = singular_parameters(c);
  ASSERT_EQ(sp.size(), 1u);
  EXPECT_TRUE(sp[0].exact);
  EXPECT_EQ(sp[0].lo, Q(1, 2));
  const CleanResult r = run(make({c}, DomainMode::bbox));
  EXPECT_EQ(count(r, "irregular_chord"), 1u);
  ASSERT_EQ(r.set.curves.size(), 3u);
  EXPECT_EQ(r.set.curves[1].degree(), 1u);  // the chord in the middle
  EXPECT_EQ(r.set.curves[1].poles.front(), r.set.curves[0].poles.back());
  EXPECT_EQ(r.set.curves[1].poles.back(), r.set.curves[2].poles.front());
  // The chord is symmetric about t = 1/2: its ends are c(1/2 - d) and c(1/2 + d).
  EXPECT_EQ(r.set.curves[1].poles.front().y, r.set.curves[1].poles.back().y);
  EXPECT_EQ(Q(r.set.curves[1].poles.front().x + r.set.curves[1].poles.back().x), Q(1));
}

TEST(CleanDuplicates, ExactAndReversedDuplicatesMerged) {
  auto cs = square(0, 0, 1, 1, "sq");
  cs.push_back(curve({P(1, 1), P(0, 1)}, {}, "dup"));       // = sq.2
  cs.push_back(curve({P(0, 1), P(1, 1)}, {}, "rev"));       // = sq.2 backwards
  const CurveSet in = make(cs);
  EXPECT_FALSE(check_input_assumptions(in).ok());
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "duplicate_merged"), 1u);
  EXPECT_EQ(count(r, "reversed_duplicate_merged"), 1u);
  EXPECT_EQ(r.set.curves.size(), 4u);
  EXPECT_EQ(segments(r.set), segments(make(square(0, 0, 1, 1, "sq"))));
}

TEST(CleanDuplicates, DuplicatedCubicsInTheInputCheck) {
  // Clip art repeats paths (a shape and its copy, or the copy reversed). The
  // exact check cannot separate a curve from its duplicate: the pair is
  // subdivided to the give-up size and reported as not certified (the
  // pieces touching at untagged points and nested pieces are decided
  // without mpq tests, core/input_checks.cpp, with the same answer). The
  // clean-up merges them, and a lens of two different cubics between the
  // same two end points stays certified clean.
  const InputCurve a = curve({P(0, 0), P(1, 3), P(4, 3), P(5, 0)}, {}, "a");
  const InputCurve b = curve({P(0, 0), P(1, 3), P(4, 3), P(5, 0)}, {}, "copy");
  const InputCurve r = curve({P(5, 0), P(4, 3), P(1, 3), P(0, 0)}, {}, "reversed");
  const InputCurve w = curve({P(0, 0), P(2, 2), P(5, 0)}, {Q(1), q("1/3"), Q(1)}, "arc");
  const InputCurve wr = curve({P(5, 0), P(2, 2), P(0, 0)}, {Q(1), q("1/3"), Q(1)}, "arc reversed");
  for (const auto& [x, y] : {std::pair{a, b}, std::pair{a, r}, std::pair{w, wr}}) {
    const InputCheckResult chk = check_input_assumptions(make({x, y}, DomainMode::bbox));
    std::size_t pairs = 0;
    for (const Violation& v : chk.violations) {
      if (v.kind != ViolationKind::intersection) continue;
      ++pairs;
      EXPECT_EQ(v.curve_a, 0);
      EXPECT_EQ(v.curve_b, 1);
      EXPECT_FALSE(v.certified);
      EXPECT_NE(v.message.find("pieces smaller than 2^-200"), std::string::npos) << v.message;
    }
    EXPECT_EQ(pairs, 1u);
    const CleanResult c = run(make({x, y}, DomainMode::bbox));
    EXPECT_EQ(count(c, "duplicate_merged") + count(c, "reversed_duplicate_merged"), 1u);
    EXPECT_EQ(c.set.curves.size(), 1u);
  }
  const InputCurve lens = curve({P(0, 0), P(1, -3), P(4, -3), P(5, 0)}, {}, "lens");
  EXPECT_TRUE(check_input_assumptions(make({a, lens}, DomainMode::bbox)).ok());
}

TEST(CleanDuplicates, ElevatedDuplicateMerged) {
  // A quadratic and the same curve written as a cubic.
  const InputCurve a = curve({P(0, 0), P(3, 3), P(6, 0)}, {}, "quad");
  const InputCurve b = curve({P(0, 0), P(2, 2), P(4, 2), P(6, 0)}, {}, "cubic");
  const CleanResult r = run(make({a, b}, DomainMode::bbox));
  EXPECT_EQ(count(r, "duplicate_merged"), 1u);
  ASSERT_EQ(r.set.curves.size(), 1u);
  EXPECT_EQ(r.set.curves[0].id, "quad");
}

TEST(CleanDuplicates, CollinearOverlapCutAndKeptOnce) {
  const CurveSet in = make({curve({P(0, 0), P(2, 0)}), curve({P(3, 0), P(1, 0)})}, DomainMode::bbox);
  EXPECT_FALSE(check_input_assumptions(in).ok());
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "collinear_overlap_merged"), 2u);
  EXPECT_EQ(segments(r.set), (std::set<Seg>{seg(P(0, 0), P(1, 0)), seg(P(1, 0), P(2, 0)), seg(P(2, 0), P(3, 0))}));
}

TEST(CleanIntersections, SegmentsSplitExactlyAtTheirCrossing) {
  const CurveSet in = make({curve({P(0, 0), P(2, 2)}), curve({P(0, 2), P(2, 0)})}, DomainMode::bbox);
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "split_exact"), 1u);
  EXPECT_EQ(segments(r.set), (std::set<Seg>{seg(P(0, 0), P(1, 1)), seg(P(1, 1), P(2, 2)), seg(P(0, 2), P(1, 1)),
                                             seg(P(1, 1), P(2, 0))}));
  EXPECT_EQ(*r.log.front().displacement, 0.0);
}

TEST(CleanIntersections, TJunctionSplitExactly) {
  // The second line ends on the first one's interior.
  const CurveSet in = make({curve({P(0, 0), P(4, 0)}), curve({P(1, 3), P(1, 0)})}, DomainMode::bbox);
  EXPECT_FALSE(check_input_assumptions(in).ok());
  const CleanResult r = run(in);
  EXPECT_EQ(segments(r.set), (std::set<Seg>{seg(P(0, 0), P(1, 0)), seg(P(1, 0), P(4, 0)), seg(P(1, 3), P(1, 0))}));
}

TEST(CleanIntersections, ParabolaAndLineAtIrrationalParametersByCertifiedRounding) {
  // y = 4t(1-t), x = 2t meets y = 1/3 at t = (1 +- sqrt(2/3)) / 2.
  const InputCurve par = curve({P(0, 0), P(1, 2), P(2, 0)}, {}, "parabola");
  const InputCurve line = curve({S("-1", "1/3"), S("3", "1/3")}, {}, "line");
  const CleanResult r = run(make({par, line}, DomainMode::bbox));
  EXPECT_EQ(count(r, "split_rounded"), 1u);
  ASSERT_EQ(r.set.curves.size(), 6u);
  // The parabola is split exactly (its pieces lie on it); the line's pieces
  // meet it at the shared points, within the logged bound of y = 1/3.
  const Change& c = r.log.front();
  ASSERT_TRUE(c.displacement.has_value());
  EXPECT_GT(*c.displacement, 0.0);
  EXPECT_LT(*c.displacement, 1e-12);
  std::size_t lines = 0;
  for (const auto& k : r.set.curves)
    if (k.degree() == 1) {
      ++lines;
      for (const auto& p : k.poles) EXPECT_LE(std::abs(to_double(p.y) - 1.0 / 3), *c.displacement);
    }
  EXPECT_EQ(lines, 3u);
}

TEST(CleanIntersections, SelfIntersectingCubicSplit) {
  // A loop: the cubic crosses itself.
  const InputCurve c = curve({P(0, 0), P(4, 4), P(-2, 4), P(2, 0)}, {}, "loop");
  const CurveSet in = make({c}, DomainMode::bbox);
  const auto v = check_input_assumptions(in).violations;
  ASSERT_FALSE(v.empty());
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "self_intersection_split"), 1u);
  EXPECT_GE(r.set.curves.size(), 4u);
}

TEST(CleanZeroAngles, TangentQuadraticsOpenedByChords) {
  // Both leave the origin along +x.
  const CurveSet in = make({curve({P(0, 0), P(1, 0), P(2, 1)}, {}, "up"), curve({P(0, 0), P(1, 0), P(2, -1)}, {}, "down")},
                           DomainMode::bbox);
  const auto v = check_input_assumptions(in).violations;
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::zero_angle_corner);
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "zero_angle_chord"), 1u);
  ASSERT_EQ(r.set.curves.size(), 4u);
  EXPECT_EQ(r.set.curves[0].degree(), 1u);
  EXPECT_EQ(r.set.curves[0].poles.front(), P(0, 0));
  // The chords end at c(s) = (2s, s^2) and (2s, -s^2).
  const Vec2<Q> e = r.set.curves[0].poles.back();
  EXPECT_EQ(e.y, Q(e.x * e.x / 4));
}

TEST(CleanRoundTrip, CleanFileUnchanged) {
  CurveSet in = read_curves(std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/fig3_cubic.json");
  ASSERT_TRUE(check_input_assumptions(in).ok());
  const CleanResult r = clean_curves(in, find_input_loops(in), {FillRule::nonzero});
  EXPECT_TRUE(r.log.empty());
  EXPECT_EQ(curves_to_json(r.set), curves_to_json(in));
  // Circles and squares that do not overlap: unchanged too.
  auto cs = square(0, 0, 2, 2, "sq");
  for (auto& c : circle(10, 0, 3, "ci")) cs.push_back(c);
  const CurveSet two = make(cs);
  const CleanResult r2 = clean_curves(two, find_input_loops(two), {FillRule::nonzero});
  EXPECT_EQ(r2.loops, 2u);
  EXPECT_TRUE(r2.log.empty());
  EXPECT_EQ(curves_to_json(r2.set), curves_to_json(two));
}

TEST(CleanUnion, TwoOverlappingSquaresNonzero) {
  auto cs = square(0, 0, 2, 2, "a");
  for (auto& c : square(1, 1, 3, 3, "b")) cs.push_back(c);
  const CurveSet in = make(cs, DomainMode::closed);
  const CleanResult r = run(in);
  EXPECT_EQ(r.loops, 2u);
  EXPECT_EQ(count(r, "union_dropped"), 4u);
  const std::set<Seg> expected{seg(P(0, 0), P(2, 0)), seg(P(2, 0), P(2, 1)), seg(P(2, 1), P(3, 1)),
                               seg(P(3, 1), P(3, 3)), seg(P(3, 3), P(1, 3)), seg(P(1, 3), P(1, 2)),
                               seg(P(1, 2), P(0, 2)), seg(P(0, 2), P(0, 0))};
  EXPECT_EQ(segments(r.set), expected);
  for (const auto& c : r.set.curves) EXPECT_EQ(c.role, CurveRole::boundary);
  EXPECT_EQ(abs(loop_area(r.set)), Q(7));  // 4 + 4 - 1, every piece kept in its loop's direction
}

TEST(CleanUnion, TwoOverlappingSquaresEvenOdd) {
  auto cs = square(0, 0, 2, 2, "a");
  for (auto& c : square(1, 1, 3, 3, "b")) cs.push_back(c);
  const CleanResult r = run(make(cs, DomainMode::closed), FillRule::evenodd);
  // The overlap is a hole: every piece separates filled from unfilled.
  EXPECT_EQ(count(r, "union_dropped"), 0u);
  EXPECT_EQ(r.set.curves.size(), 12u);
  for (const auto& c : r.set.curves) EXPECT_EQ(c.role, CurveRole::boundary);
}

TEST(CleanUnion, TwoOverlappingCirclesAsRationalArcs) {
  // Radius 5 about (0, 0) and (6, 0): they cross at (3, 4) and (3, -4).
  auto cs = circle(0, 0, 5, "a");
  for (auto& c : circle(6, 0, 5, "b")) cs.push_back(c);
  const CurveSet in = make(cs, DomainMode::closed);
  EXPECT_FALSE(check_input_assumptions(in).ok());
  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "split_exact"), 2u) << "the crossings are rational points at rational parameters";
  EXPECT_EQ(count(r, "union_dropped"), 4u);
  ASSERT_EQ(r.set.curves.size(), 8u);
  std::set<Vec2<Q>> ends;
  for (const auto& c : r.set.curves) {
    EXPECT_EQ(c.role, CurveRole::boundary);
    EXPECT_EQ(c.degree(), 2u);
    ends.insert(c.poles.front());
    ends.insert(c.poles.back());
  }
  EXPECT_EQ(ends, (std::set<Vec2<Q>>{P(3, 4), P(3, -4), P(0, 5), P(-5, 0), P(0, -5), P(6, 5), P(11, 0), P(6, -5)}));
}

TEST(CleanIntersections, LongLineAcrossASmallArcFoundInBothOrders) {
  // DejaVu Sans uni06AB: the line's box holds the whole arc, so the search
  // must shrink the line too (it found nothing before: budget exhausted).
  const HomogeneousCurve line = restricted(curve({P(1833, 1370), P(1238, 1120)}));
  const HomogeneousCurve arc = restricted(curve({P(1569, 1339), P(1661, 1339), P(1725, 1276)}));
  EXPECT_EQ(find_crossings(line, arc, 1500 * std::ldexp(1.0, -40), 200000).size(), 1u);
  EXPECT_EQ(find_crossings(arc, line, 1500 * std::ldexp(1.0, -40), 200000).size(), 1u);
  EXPECT_EQ(find_crossings(arc, line, 1500 * std::ldexp(1.0, -40), 1000).size(), 1u) << "in a few pair tests";
}

namespace {

bool is_double(const Q& x) { return exact_double(x); }

std::size_t non_double_coordinates(const CurveSet& s) {
  std::size_t n = 0;
  for (const auto& c : s.curves)
    for (const auto& p : c.poles) n += !is_double(p.x) + !is_double(p.y);
  return n;
}

}  // namespace

TEST(CleanCoordinates, OutputWrittenAsDoublesByDefaultExactOnRequest) {
  // The parabola and line of the certified-rounding test, and a third curve,
  // unchanged by the other steps, that shares the line's end point (-1, 1/3).
  const InputCurve par = curve({P(0, 0), P(1, 2), P(2, 0)}, {}, "parabola");
  const InputCurve line = curve({S("-1", "1/3"), S("3", "1/3")}, {}, "line");
  const InputCurve stem = curve({S("-1", "1/3"), S("-1", "2")}, {}, "stem");
  const CurveSet in = make({par, line, stem}, DomainMode::bbox);

  CleanOptions exact;
  exact.coordinates = CoordinateMode::exact;
  const CleanResult re = clean_curves(in, find_input_loops(in), {FillRule::nonzero}, exact);
  ASSERT_TRUE(re.passes_after);
  EXPECT_EQ(count(re, "rounded_to_double"), 0u);
  EXPECT_GT(non_double_coordinates(re.set), 4u) << "1/3 and the split points at t ~ (1 +- sqrt(2/3))/2";

  const CleanResult r = run(in);
  EXPECT_EQ(count(r, "split_rounded"), 1u);
  EXPECT_EQ(count(r, "kept_exact"), 0u);
  // One entry per input curve that moved: the parabola's and the line's
  // pieces, and the stem (its 1/3).
  EXPECT_EQ(count(r, "rounded_to_double"), 3u);
  ASSERT_EQ(r.set.curves.size(), re.set.curves.size());
  EXPECT_EQ(non_double_coordinates(r.set), 0u);
  // The shared end point is rounded the same way in both curves.
  const Vec2<Q> shared{Q(-1), rational_from_double(nearest_double(Q(1, 3)))};
  std::size_t at_stem = 0;
  for (const auto& c : r.set.curves)
    for (const auto& p : {c.poles.front(), c.poles.back()}) at_stem += p == shared;
  EXPECT_EQ(at_stem, 2u);
  // Every move is at most half an ulp per coordinate, and logged.
  for (const Change& c : r.log)
    if (c.kind == "rounded_to_double") {
      ASSERT_TRUE(c.displacement.has_value());
      EXPECT_GT(*c.displacement, 0.0);
      EXPECT_LT(*c.displacement, 1e-15);
    }
  // The same pieces, each control point within that bound of the exact one.
  for (std::size_t i = 0; i < r.set.curves.size(); ++i) {
    ASSERT_EQ(r.set.curves[i].poles.size(), re.set.curves[i].poles.size());
    for (std::size_t j = 0; j < r.set.curves[i].poles.size(); ++j) {
      EXPECT_LE(std::abs(to_double(Q(r.set.curves[i].poles[j].x - re.set.curves[i].poles[j].x))), 1e-15);
      EXPECT_LE(std::abs(to_double(Q(r.set.curves[i].poles[j].y - re.set.curves[i].poles[j].y))), 1e-15);
    }
  }
}

TEST(CleanCoordinates, PieceWhoseRoundingWouldTouchAnotherCurveWrittenFiner) {
  // r = the double nearest 1/3 (below it). A vertical line x = r, and an
  // irregular cubic (repeated first pole) from (1/3, 0) to (2, 0) that step 1
  // straightens into the line (1/3, 0)-(2, 0). Exact, it clears x = r by
  // 1/3 - r (about 2^-56); rounded to doubles, its end point (r, 0) would lie
  // on the vertical line's interior (a T-junction, a Sec. 3.1 (c) violation),
  // so the piece is written on the finer grid (2^-64 of the input's size
  // rounded up to a power of two: the size is 2 < 2^2, so 2^-62), where it
  // still clears the line.
  const Q r = rational_from_double(nearest_double(Q(1, 3)));
  ASSERT_LT(r, Q(1, 3));
  const InputCurve wall = curve({{r, Q(-1)}, {r, Q(1)}}, {}, "wall");
  const InputCurve cusp = curve({S("1/3", "0"), S("1/3", "0"), P(2, 0), P(2, 0)}, {}, "irregular");
  const CurveSet in = make({wall, cusp}, DomainMode::bbox);
  const CleanResult out = run(in);
  EXPECT_EQ(count(out, "irregular_straightened"), 1u);
  EXPECT_EQ(count(out, "rounded_to_fine_grid"), 1u);
  EXPECT_EQ(count(out, "kept_exact"), 0u);
  EXPECT_EQ(count(out, "rounded_to_double"), 0u);
  ASSERT_EQ(out.set.curves.size(), 2u);
  const Q x = out.set.curves[1].poles.front().x;
  const Q grid(1, mpz_class(1) << 62);
  EXPECT_GT(x, r);
  EXPECT_LE(abs(Q(x - Q(1, 3))), Q(grid / 2));
  EXPECT_EQ(Q(x / grid).get_den(), 1) << "a multiple of the grid";
  EXPECT_FALSE(is_double(x));
}
