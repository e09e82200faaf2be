#include <gtest/gtest.h>

#include "core/curve_io.hpp"

using namespace bguard;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_curves(text, "t.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CurveIO, AuthorsFormWithLineCropAndMisspeltWeights) {
  const auto set = parse_curves(R"([
    {"type": "BezierCurve", "poles": [[0, 0], [1, 2], [3, 0]], "curve_id": 7},
    {"type": "Line", "start": [3, 0], "end": ["1/3", 0.1]},
    {"type": "RationalBezier", "poles": [[0,0],[1,1],[2,0]], "weigths": [1, 1, 1], "paras": [0.25, "3/4"]}
  ])", "t.json");
  EXPECT_EQ(set.format, "authors");
  ASSERT_EQ(set.curves.size(), 3u);
  EXPECT_EQ(set.curves[0].id, "7");
  EXPECT_EQ(set.curves[0].degree(), 2u);
  EXPECT_EQ(set.curves[1].poles[1].x, Rational(1, 3));
  EXPECT_EQ(set.curves[1].poles[1].y, rational_from_double(0.1));  // the exact double, not 1/10
  EXPECT_TRUE(set.curves[2].is_polynomial());
  EXPECT_EQ(set.curves[2].t_start, Rational(1, 4));
  EXPECT_EQ(set.curves[2].t_end, Rational(3, 4));
  EXPECT_EQ(set.max_degree(), 2u);
}

TEST(CurveIO, BguardFormRolesAndRoundTrip) {
  const auto set = parse_curves(R"({"format": "bguard-curves", "version": 1, "domain": "closed",
    "curves": [{"id": "outer", "role": "boundary", "poles": [[0,0],[1,0]]},
               {"id": "i", "role": "interface", "poles": [[0,0],["1/7",1]], "weights": [1, 2]},
               {"role": "feature", "poles": [[0,0],[1,1]], "interval": [0, "1/2"]}]})", "t.json");
  EXPECT_EQ(set.domain, DomainMode::closed);
  EXPECT_EQ(set.curves[1].role, CurveRole::interface);
  EXPECT_FALSE(set.curves[1].is_polynomial());
  EXPECT_EQ(set.curves[2].id, "2");
  const auto again = parse_curves(curves_to_json(set), "again.json");
  ASSERT_EQ(again.curves.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(again.curves[k].poles, set.curves[k].poles);
    EXPECT_EQ(again.curves[k].weights, set.curves[k].weights);
    EXPECT_EQ(again.curves[k].role, set.curves[k].role);
    EXPECT_EQ(again.curves[k].t_end, set.curves[k].t_end);
  }
}

TEST(CurveIO, BadInputNamesFileCurveAndReason) {
  EXPECT_NE(error_of("[1, 2"), "");
  EXPECT_NE(error_of("[1, 2").find("malformed JSON"), std::string::npos);
  EXPECT_NE(error_of("{}").find("expected a JSON array"), std::string::npos);
  EXPECT_NE(error_of("[]").find("no curves"), std::string::npos);
  const std::string deg0 = error_of(R"([{"type": "BezierCurve", "poles": [[0, 0]], "curve_id": "a"}])");
  EXPECT_NE(deg0.find("t.json: curve 0 (id \"a\")"), std::string::npos) << deg0;
  EXPECT_NE(deg0.find("degree 0"), std::string::npos) << deg0;
  EXPECT_NE(error_of(R"([{"type": "BezierCurve", "poles": [[0, 0], [1, "x"]]}])").find("pole 1.y"), std::string::npos);
  EXPECT_NE(error_of(R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 1e300]]}])").find("admissible coordinate range"), std::string::npos);
  EXPECT_NE(error_of(R"([{"type": "BezierCurve", "poles": [[0, 0], [1e-300, 1]]}])").find("admissible coordinate range"), std::string::npos);
  EXPECT_NE(error_of(R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 1]], "weights": [1, 0]}])").find("not positive"), std::string::npos);
  EXPECT_NE(error_of(R"([{"type": "Spline", "poles": [[0, 0], [1, 1]]}])").find("unknown \"type\""), std::string::npos);
  EXPECT_NE(error_of(R"([{"type": "BezierCurve", "poles": [[0, 0], [true, 1]]}])").find("expected a number"), std::string::npos);
  EXPECT_NE(error_of(R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 1]], "paras": [0.5, 0.5]}])").find("0 <= t0 < t1 <= 1"), std::string::npos);
}

TEST(CurveIO, UnreadablePathIsAnIoError) {
  EXPECT_THROW(read_curves("/nonexistent/dir/x.json"), IoError);
}
