// SVG import (core/svg_import): every path command absolute and relative,
// shapes, nested transforms and <use>, arcs as rational quadratics with their
// exact (hand-computed) poles and weights, fill rules and holes, and refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/input_checks.hpp"
#include "core/svg_import.hpp"

namespace bguard {
namespace {

namespace fs = std::filesystem;

Rational Q(const char* s) { return *parse_decimal(s); }
Vec2<Rational> P(const char* x, const char* y) { return {Q(x), Q(y)}; }

class SvgImport : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("bguard_svg_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  std::string write(const std::string& body, const std::string& name = "t.svg") {
    const fs::path p = dir / name;
    std::ofstream(p) << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\">" << body
                     << "</svg>";
    return p.string();
  }
  ImportResult curves(const std::string& body) {
    SvgOptions o;
    o.as = ImportAs::curves;
    return import_svg(write(body), o, false);
  }
  ImportResult fill(const std::string& body, bool checks = true) { return import_svg(write(body), SvgOptions{}, checks); }
};

void expect_curve(const InputCurve& c, std::vector<Vec2<Rational>> poles, std::vector<Rational> weights = {}) {
  EXPECT_EQ(c.poles, poles) << c.id;
  EXPECT_EQ(c.weights, weights) << c.id;
}

TEST_F(SvgImport, EveryPathCommandAbsoluteAndRelative) {
  // Hand-traced: each comment is the current point after the command.
  const ImportResult r = curves(
      "<path d='M 10 20 L 30 20 l 0 10 H 5 h 1 V 0 v 2 "  // (30,20) (30,30) (5,30) (6,30) (6,0) (6,2)
      "C 7 2 8 3 9 4 S 12 6 13 7 "                         // (9,4); S reflects (8,3) about (9,4): (10,5)
      "c 1 0 2 1 3 1 s 2 0 2.5 -0.5 "                      // (16,8), ctrl2 (15,8); s: c1 = (17,8), c2 (18,8), end (18.5,7.5)
      "Q 15 9 16 7.5 T 18 7.5 "                            // T reflects (15,9) about (16,7.5): (17,6), end (18,7.5)
      "q 1 1 2 0 t 2 0 z'/>");                             // (20,7.5) ctrl (19,8.5); t: ctrl (21,6.5), end (22,7.5); z to (10,20)
  const auto& c = r.set.curves;
  ASSERT_EQ(c.size(), 15u);
  expect_curve(c[0], {P("10", "20"), P("30", "20")});
  expect_curve(c[1], {P("30", "20"), P("30", "30")});
  expect_curve(c[2], {P("30", "30"), P("5", "30")});
  expect_curve(c[3], {P("5", "30"), P("6", "30")});
  expect_curve(c[4], {P("6", "30"), P("6", "0")});
  expect_curve(c[5], {P("6", "0"), P("6", "2")});
  expect_curve(c[6], {P("6", "2"), P("7", "2"), P("8", "3"), P("9", "4")});
  expect_curve(c[7], {P("9", "4"), P("10", "5"), P("12", "6"), P("13", "7")});
  expect_curve(c[8], {P("13", "7"), P("14", "7"), P("15", "8"), P("16", "8")});
  expect_curve(c[9], {P("16", "8"), P("17", "8"), P("18", "8"), P("18.5", "7.5")});
  expect_curve(c[10], {P("18.5", "7.5"), P("15", "9"), P("16", "7.5")});
  expect_curve(c[11], {P("16", "7.5"), P("17", "6"), P("18", "7.5")});
  expect_curve(c[12], {P("18", "7.5"), P("19", "8.5"), P("20", "7.5")});
  expect_curve(c[13], {P("20", "7.5"), P("21", "6.5"), P("22", "7.5")});
  expect_curve(c[14], {P("22", "7.5"), P("10", "20")});
  EXPECT_EQ(r.set.domain, DomainMode::bbox);
}

TEST_F(SvgImport, CompactPathSyntaxAndImplicitCommands) {
  // "M" pairs continue as line-tos, "m" as relative ones; numbers run together
  // ("-1.5.5" is -1.5, 0.5); exponents exact.
  const ImportResult r = curves("<path d='m1,1 2,0 0,2M0 0-1.5.5 1e1,2E-1'/>");
  const auto& c = r.set.curves;
  ASSERT_EQ(c.size(), 4u);
  expect_curve(c[0], {P("1", "1"), P("3", "1")});
  expect_curve(c[1], {P("3", "1"), P("3", "3")});
  expect_curve(c[2], {P("0", "0"), P("-1.5", "0.5")});
  expect_curve(c[3], {P("-1.5", "0.5"), P("10", "0.2")});
  EXPECT_EQ(c[3].poles[1].y, Rational(1, 5));  // 0.2 exactly, not the double
}

TEST_F(SvgImport, QuarterCircleArcIsExact) {
  // Sweep pi/2: cos(pi/4) is irrational, but poles (1,0), (1,1), (0,1) with
  // weights (1, 1/2, 1/2) are exactly the quarter circle: w1^2/(w0 w2) = 1/2
  // = cos^2(pi/4), the standard form's (1, sqrt(2)/2, 1) after a Moebius
  // reparametrisation.
  const ImportResult r = curves("<path d='M 1 0 A 1 1 0 0 1 0 1'/>");
  ASSERT_EQ(r.set.curves.size(), 1u);
  expect_curve(r.set.curves[0], {P("1", "0"), P("1", "1"), P("0", "1")}, {1, Rational(1, 2), Rational(1, 2)});
  // Relative form, other sweep flag: the same quarter circle about (1, 1).
  const ImportResult s = curves("<path d='M 1 0 a 1 1 0 0 0 -1 1'/>");
  ASSERT_EQ(s.set.curves.size(), 1u);
  expect_curve(s.set.curves[0], {P("1", "0"), P("0", "0"), P("0", "1")}, {1, Rational(1, 2), Rational(1, 2)});
  // Flags and numbers without separators: the same arc.
  const ImportResult u = curves("<path d='M1 0A1 1 0 010 1'/>");
  ASSERT_EQ(u.set.curves.size(), 1u);
  expect_curve(u.set.curves[0], {P("1", "0"), P("1", "1"), P("0", "1")}, {1, Rational(1, 2), Rational(1, 2)});
  EXPECT_EQ(r.notes.kinds.count("arc centre irrational: centre rounded, arc within 2^-52 x the ellipse's larger "
                                "semi-axis of it (docs/formats.md)"),
            0u);
}

TEST_F(SvgImport, LargeArcAndHalfCircleSplitBelowPi) {
  // Large arc of 3pi/2 around (0,0): three pieces at -B = (-1,0)... each a quarter.
  const ImportResult r = curves("<path d='M 1 0 A 1 1 0 1 0 0 1'/>");
  ASSERT_EQ(r.set.curves.size(), 3u);
  const Rational h(1, 2);
  // clockwise (sweep 0) from (1,0): through (0,-1), (-1,0) to (0,1).
  expect_curve(r.set.curves[0], {P("1", "0"), P("1", "-1"), P("0", "-1")}, {1, h, h});
  expect_curve(r.set.curves[1], {P("0", "-1"), P("-1", "-1"), P("-1", "0")}, {1, h, h});
  expect_curve(r.set.curves[2], {P("-1", "0"), P("-1", "1"), P("0", "1")}, {1, h, h});
  // Half circle (sweep exactly pi): split at the quarter point.
  const ImportResult s = curves("<path d='M 2 0 A 1 1 0 0 1 0 0'/>");
  ASSERT_EQ(s.set.curves.size(), 2u);
  expect_curve(s.set.curves[0], {P("2", "0"), P("2", "1"), P("1", "1")}, {1, h, h});
  expect_curve(s.set.curves[1], {P("1", "1"), P("0", "1"), P("0", "0")}, {1, h, h});
  // Radii too small: SVG scales them up to the half circle on the chord.
  const ImportResult t = curves("<path d='M 2 0 A 0.5 0.5 0 0 1 0 0'/>");
  ASSERT_EQ(t.set.curves.size(), 2u);
  expect_curve(t.set.curves[0], {P("2", "0"), P("2", "1"), P("1", "1")}, {1, h, h});
}

TEST_F(SvgImport, ArcWithIrrationalCentreUsesTheDocumentedApproximation) {
  // M 0 0 A 1 1 0 0 1 1 0: chord 1, centre (1/2, sqrt(3)/2). sigma = sqrt(3)
  // is replaced by the simplest rational in [floor(sqrt(3) 2^53) / 2^53,
  // (floor(sqrt(3) 2^53) + 1) / 2^53), computed by hand (Stern-Brocot):
  // s = 138907099/80198051. Centre (1/2, s/2); the middle pole is the
  // tangents' intersection (1/2, -1/(2 s)); k = s^2 / (1 + s^2) (cos^2 30
  // degrees = 3/4 for s = sqrt(3)).
  const Rational s(mpz_class("138907099"), mpz_class("80198051"));
  const ImportResult r = curves("<path d='M 0 0 A 1 1 0 0 1 1 0'/>");
  ASSERT_EQ(r.set.curves.size(), 1u);
  const Rational k = s * s / (1 + s * s);
  expect_curve(r.set.curves[0], {P("0", "0"), {Rational(1, 2), Rational(-1 / (2 * s))}, P("1", "0")}, {1, k, k});
  // The documented bound: |s - sqrt(3)| < 2^-53, so |s^2 - 3| < 2^-51.
  const Rational tol(1, mpz_class(1) << 51);
  EXPECT_LT(abs(Rational(s * s - 3)), tol);
  EXPECT_EQ(r.notes.kinds.count("arc centre irrational: centre rounded, arc within 2^-52 x the ellipse's larger "
                                "semi-axis of it (docs/formats.md)"),
            1u);
}

TEST_F(SvgImport, EllipticArcWithRightAngleRotation) {
  // rx = 2, ry = 1 rotated by 90 degrees: a quarter of the ellipse with
  // vertical semi-axis 2 about (0, 0), from (1, 0) to (0, 2).
  const ImportResult r = curves("<path d='M 1 0 A 2 1 90 0 1 0 2'/>");
  ASSERT_EQ(r.set.curves.size(), 1u);
  expect_curve(r.set.curves[0], {P("1", "0"), P("1", "2"), P("0", "2")}, {1, Rational(1, 2), Rational(1, 2)});
}

TEST_F(SvgImport, CircleIsAClosedLoopOfFourExactQuarters) {
  const ImportResult r = fill("<circle cx='3' cy='4' r='2'/>");
  const auto& c = r.set.curves;
  ASSERT_EQ(c.size(), 4u);
  const Rational h(1, 2);
  expect_curve(c[0], {P("5", "4"), P("5", "6"), P("3", "6")}, {1, h, h});
  expect_curve(c[1], {P("3", "6"), P("1", "6"), P("1", "4")}, {1, h, h});
  expect_curve(c[2], {P("1", "4"), P("1", "2"), P("3", "2")}, {1, h, h});
  expect_curve(c[3], {P("3", "2"), P("5", "2"), P("5", "4")}, {1, h, h});
  EXPECT_EQ(r.set.domain, DomainMode::closed);
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_EQ(r.loops[0].role, "boundary");
  EXPECT_EQ(r.loops[0].orientation, 1);
  EXPECT_TRUE(r.checked);
  EXPECT_TRUE(r.check_counts.empty()) << (r.check_messages.empty() ? "" : r.check_messages.front());
}

TEST_F(SvgImport, RoundedRectAndEllipse) {
  const ImportResult r = fill("<rect x='0' y='0' width='10' height='6' rx='2'/>");
  const auto& c = r.set.curves;
  ASSERT_EQ(c.size(), 8u);  // ry defaults to rx
  const Rational h(1, 2);
  expect_curve(c[0], {P("2", "0"), P("8", "0")});
  expect_curve(c[1], {P("8", "0"), P("10", "0"), P("10", "2")}, {1, h, h});
  expect_curve(c[3], {P("10", "4"), P("10", "6"), P("8", "6")}, {1, h, h});
  expect_curve(c[7], {P("0", "2"), P("0", "0"), P("2", "0")}, {1, h, h});
  // rx clamped to half the width: the top and bottom lines vanish.
  const ImportResult p = fill("<rect width='4' height='6' rx='5' ry='1'/>");
  EXPECT_EQ(p.set.curves.size(), 6u);
  const ImportResult e = fill("<ellipse cx='0' cy='0' rx='3' ry='1'/>");
  ASSERT_EQ(e.set.curves.size(), 4u);
  expect_curve(e.set.curves[0], {P("3", "0"), P("3", "1"), P("0", "1")}, {1, h, h});
}

TEST_F(SvgImport, LinePolylinePolygon) {
  const ImportResult r = curves("<line x1='0' y1='0' x2='1' y2='2'/><polyline points='0,0 1,0 1,1'/>"
                                "<polygon points='5 5 6 5 6 6'/>");
  const auto& c = r.set.curves;
  ASSERT_EQ(c.size(), 1u + 2u + 3u);
  expect_curve(c[0], {P("0", "0"), P("1", "2")});
  expect_curve(c[2], {P("1", "0"), P("1", "1")});
  expect_curve(c[5], {P("6", "6"), P("5", "5")});
}

TEST_F(SvgImport, NestedTransformsAndUse) {
  // translate(10,0) o matrix(0 1 -1 0 0 0) o scale(2, 3): (x, y) -> (10 - 3y, 2x).
  const ImportResult r = curves(
      "<g transform='translate(10,0)'><g transform='matrix(0 1 -1 0 0 0)'>"
      "<path transform='scale(2 3)' d='M 1 0 L 1 1'/></g></g>"
      "<defs><path id='seg' d='M 0 0 L 1 0'/><g id='grp' transform='rotate(90)'><use xlink:href='#seg' x='1'/></g></defs>"
      "<use href='#grp' x='5' y='5' transform='translate(100 0)'/>"
      "<path transform='rotate(180, 1, 1) skewX(45)' d='M 0 1 L 0 0'/>");
  const auto& c = r.set.curves;
  ASSERT_EQ(c.size(), 3u);
  expect_curve(c[0], {P("10", "2"), P("7", "2")});
  // use: translate(100,0) translate(5,5) rotate(90) translate(1,0): (x,y) -> (105 - y, 5 + x + 1).
  expect_curve(c[1], {P("105", "6"), P("105", "7")});
  // rotate(180 about (1,1)) o skewX(45): (x, y) -> (2 - x - y, 2 - y).
  expect_curve(c[2], {P("1", "1"), P("2", "2")});
}

TEST_F(SvgImport, NonRightRotationIsAnExactRationalRotation) {
  const ImportResult r = curves("<path transform='rotate(30)' d='M 0 0 L 1 0'/>");
  ASSERT_EQ(r.set.curves.size(), 1u);
  const Vec2<Rational> e = r.set.curves[0].poles[1];
  EXPECT_EQ(e.x * e.x + e.y * e.y, 1);  // still a rotation, exactly
  EXPECT_NEAR(e.x.get_d(), 0.8660254037844386, 1e-15);
  EXPECT_NEAR(e.y.get_d(), 0.5, 1e-15);
  EXPECT_EQ(r.notes.kinds.count("rotation by a non-right angle: exact rational rotation within 2^-54 rad (docs/formats.md)"), 1u);
}

TEST_F(SvgImport, EvenOddHoleAndNonzeroSameOrientation) {
  // Two nested squares drawn in the same direction: evenodd makes a hole
  // (both boundary); nonzero fills the inner one too (winding 2), so the
  // inner loop is an interface curve inside the domain.
  const std::string squares = "d='M 0 0 L 10 0 L 10 10 L 0 10 Z M 2 2 L 8 2 L 8 8 L 2 8 Z'";
  const ImportResult eo = fill("<path fill-rule='evenodd' " + squares + "/>");
  ASSERT_EQ(eo.loops.size(), 2u);
  EXPECT_EQ(eo.loops[0].role, "boundary");
  EXPECT_EQ(eo.loops[1].role, "boundary");
  EXPECT_TRUE(eo.loops[1].filled_outside);
  EXPECT_FALSE(eo.loops[1].filled_inside);
  const ImportResult nz = fill("<path style='fill-rule:nonzero' " + squares + "/>");
  EXPECT_EQ(nz.loops[0].role, "boundary");
  EXPECT_EQ(nz.loops[1].role, "interface");
  ASSERT_EQ(nz.set.curves.size(), 8u);
  EXPECT_EQ(nz.set.curves[4].role, CurveRole::interface);
  // Nonzero with the inner square reversed: a hole again.
  const ImportResult rev = fill("<path d='M 0 0 L 10 0 L 10 10 L 0 10 Z M 2 2 L 2 8 L 8 8 L 8 2 Z'/>");
  EXPECT_EQ(rev.loops[1].role, "boundary");
  EXPECT_EQ(rev.loops[1].orientation, -1);
  // Two shapes: a disk drawn over a larger disk is inside the union.
  const ImportResult two = fill("<circle r='5'/><circle r='1' fill='red'/>");
  EXPECT_EQ(two.loops[0].role, "boundary");
  EXPECT_EQ(two.loops[1].role, "interface");
  EXPECT_TRUE(two.check_counts.empty());
}

TEST_F(SvgImport, FillModeClosesOpenSubpathsAndReportsStrokes) {
  const ImportResult r = fill("<path d='M 0 0 L 4 0 L 4 3' stroke='black'/><path d='M 9 9 L 10 10' fill='none' stroke='red'/>");
  ASSERT_EQ(r.set.curves.size(), 3u);
  expect_curve(r.set.curves[2], {P("4", "3"), P("0", "0")});  // the implicit closing line of filling
  ASSERT_TRUE(r.notes.has_warnings());
  EXPECT_EQ(r.notes.kinds.at("stroke not imported (its filled region is)").count, 1u);
  EXPECT_EQ(r.notes.kinds.at("stroke-only shape not imported (fill mode reads filled regions)").count, 1u);
}

TEST_F(SvgImport, UnsupportedFeaturesAreReported) {
  const ImportResult r = fill("<style>path{fill:none}</style><text>hi</text><image href='http://127.0.0.1:9/x.png'/>"
                              "<rect width='1' height='1' clip-path='url(#c)'/><rect width='50%' height='1'/>");
  EXPECT_EQ(r.set.curves.size(), 4u);
  for (const char* k : {"CSS style sheet not applied (presentation attributes and style= are)",
                        "<text> not imported (not curve geometry bguard reads; never fetched)",
                        "<image> not imported (not curve geometry bguard reads; never fetched)",
                        "clip-path not applied (the unclipped, unmasked geometry is read)",
                        "relative length unit \"%\" in width (needs a viewport or font): element skipped"})
    EXPECT_TRUE(r.notes.kinds.count(k) && r.notes.kinds.at(k).warning) << k;
  // read_curves (bguard mesh on an .svg) refuses instead of leaving them out.
  try {
    read_curves(write("<text>hi</text><circle r='1'/>", "warn.svg"));
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bguard import svg"), std::string::npos) << e.what();
  }
  const CurveSet ok = read_curves(write("<circle r='1'/>", "ok.svg"));
  EXPECT_EQ(ok.curves.size(), 4u);
  EXPECT_EQ(ok.domain, DomainMode::closed);
}

TEST_F(SvgImport, BadInputNamesTheElement) {
  auto refused = [&](const std::string& body, const std::string& needle) {
    try {
      fill(body, false);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused("<path id='p7' d='M 0 0 L 1 x'/>", "<path id=\"p7\"> (line 1): expected a number at character 11");
  refused("<path d='L 0 0'/>", "must begin with M");
  refused("<path d='M 0 0 L NaN 1 Z'/>", "expected a number");
  refused("<path d='M 0 0 L 1e200 1 L 0 1 Z'/>", "outside the admissible range");
  refused("<path d='M 0 0 L 1e999999 1'/>", "exponent beyond");
  refused("<g id='a'><use href='#a'/></g>", "recursive <use>");
  refused("<g id='a'><use href='#b'/></g><g id='b'><use href='#a'/></g>", "recursive <use>");
  refused("<use href='other.svg#a'/>", "external references are refused");
  refused("<path transform='rotate(1 2)' d='M 0 0 L 1 1 L 0 1 Z'/>", "rotate() with 2 arguments");
  refused("<path d='M 0 0 L 1 0 L 1 1 Z' fill-rule='winding'/>", "unknown fill-rule");
}

}  // namespace
}  // namespace bguard
