// `bguard clean`: the command on a file with every defect kind (log with the
// curve, kind and reason of each change; output passes the check and cleans
// to itself byte for byte), SVG input with its shapes' fill rules and
// painting order, a real glyph whose contours overlap on purpose cleaned,
// meshed on the exact backend and certified, and bad input refused.
#include <gtest/gtest.h>

#include "tests/run_command.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using CliRun = bguard::test::CmdResult;

CliRun run(const std::string& args) {
  return bguard::test::run_command("ulimit -v 4194304; timeout 120 " + std::string(BGUARD_BINARY) + " " + args);
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class CleanCli : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("bguard_clean_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string path(const std::string& name) { return (dir / name).string(); }
};

std::map<std::string, int> kinds(const nlohmann::json& log) {
  std::map<std::string, int> k;
  for (const auto& c : log["changes"]) ++k[c["kind"].get<std::string>()];
  return k;
}

}  // namespace

TEST_F(CleanCli, EveryDefectKindLoggedAndTheOutputCleansToItself) {
  // bbox domain: a point curve, a straight irregular quadratic, a cubic with a
  // repeated end pole, an interior cusp, a duplicate, a reversed duplicate,
  // overlapping collinear lines, crossing lines, a self-intersecting cubic, a
  // zero-angle corner.
  const std::string in = write("messy.json", R"({"format": "bguard-curves", "version": 1, "domain": "bbox", "curves": [
    {"id": "point", "poles": [[50, 50], [50, 50]]},
    {"id": "straight-rep", "poles": [[0, 10], [0, 10], [4, 10]]},
    {"id": "end-rep", "poles": [[0, 20], [0, 20], [1, 21], [2, 20]]},
    {"id": "cusp", "poles": [[10, 20], [11, 21], [10, 21], [11, 20]]},
    {"id": "dup-a", "poles": [[20, 0], [21, 1], [22, 0]]},
    {"id": "dup-b", "poles": [[20, 0], [21, 1], [22, 0]]},
    {"id": "dup-rev", "poles": [[22, 0], [21, 1], [20, 0]]},
    {"id": "col-a", "poles": [[30, 0], [32, 0]]},
    {"id": "col-b", "poles": [[33, 0], [31, 0]]},
    {"id": "x-a", "poles": [[40, 0], [42, 2]]},
    {"id": "x-b", "poles": [[40, 2], [42, 0]]},
    {"id": "loop", "poles": [[50, 0], [54, 4], [48, 4], [52, 0]]},
    {"id": "za-up", "poles": [[60, 0], [61, 0], [62, 1]]},
    {"id": "za-down", "poles": [[60, 0], [61, 0], [62, -1]]}]})");
  const CliRun before = run("mesh " + in + " -o " + path("m.json"));
  EXPECT_EQ(before.code, 3) << before.output;
  const CliRun r = run("clean " + in + " -o " + path("clean.json") + " --log " + path("log.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("after: passed"), std::string::npos) << r.output;
  const auto log = nlohmann::json::parse(slurp(path("log.json")));
  EXPECT_EQ(log["format"], "bguard-clean-log");
  EXPECT_EQ(log["version"], 1);
  EXPECT_EQ(log["input_curves"], 14);
  EXPECT_EQ(log["input_check_after"], "passed");
  const auto k = kinds(log);
  EXPECT_EQ(k.at("point_curve_dropped"), 1);
  EXPECT_EQ(k.at("irregular_straightened"), 1);
  EXPECT_EQ(k.at("irregular_chord"), 2);
  EXPECT_EQ(k.at("duplicate_merged"), 1);
  EXPECT_EQ(k.at("reversed_duplicate_merged"), 1);
  EXPECT_EQ(k.at("collinear_overlap_merged"), 2);
  EXPECT_EQ(k.at("split_exact"), 1);
  EXPECT_EQ(k.at("self_intersection_split"), 1);
  EXPECT_EQ(k.at("zero_angle_chord"), 1);
  EXPECT_EQ(k.count("rejected"), 0u);
  for (const auto& c : log["changes"]) {
    EXPECT_TRUE(c.contains("curve") && c.contains("id") && c.contains("reason"));
    EXPECT_FALSE(c["reason"].get<std::string>().empty());
  }
  // The first change names the point curve by index and id.
  EXPECT_EQ(log["changes"][0]["curve"], 0);
  EXPECT_EQ(log["changes"][0]["id"], "point");
  // The output meshes, and cleaning it again changes nothing.
  EXPECT_EQ(run("mesh " + path("clean.json") + " -o " + path("m.json")).code, 0);
  const CliRun again = run("clean " + path("clean.json") + " -o " + path("clean2.json") + " --log " + path("log2.json"));
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(slurp(path("clean2.json")), slurp(path("clean.json")));
  EXPECT_TRUE(nlohmann::json::parse(slurp(path("log2.json")))["changes"].empty());
}

TEST_F(CleanCli, SvgShapesUnionByFillRuleAndPaintingOrder) {
  // One path, two overlapping circles, nonzero: their union (8 arcs, all boundary).
  const std::string one = write("one.svg",
      "<svg xmlns='http://www.w3.org/2000/svg'><path d='M 5 0 A 5 5 0 0 1 -5 0 A 5 5 0 0 1 5 0 Z "
      "M 11 0 A 5 5 0 0 1 1 0 A 5 5 0 0 1 11 0 Z'/></svg>");
  CliRun r = run("clean " + one + " -o " + path("one.json") + " --log " + path("one.log"));
  ASSERT_EQ(r.code, 0) << r.output;
  auto out = nlohmann::json::parse(slurp(path("one.json")));
  int boundary = 0;
  for (const auto& c : out["curves"]) boundary += c["role"] == "boundary";
  EXPECT_EQ(boundary, int(out["curves"].size()));
  EXPECT_EQ(kinds(nlohmann::json::parse(slurp(path("one.log")))).at("union_dropped"), 2 * 2);
  // Two circle elements: the later is painted on top, so the earlier one's
  // arcs under it are hidden (dropped) and the later one's arcs inside the
  // earlier separate two colours (interface).
  const std::string two = write("two.svg",
      "<svg xmlns='http://www.w3.org/2000/svg'><circle cx='0' cy='0' r='5'/><circle cx='6' cy='0' r='5'/></svg>");
  r = run("clean " + two + " -o " + path("two.json") + " --log " + path("two.log"));
  ASSERT_EQ(r.code, 0) << r.output;
  out = nlohmann::json::parse(slurp(path("two.json")));
  int interface = 0;
  for (const auto& c : out["curves"]) interface += c["role"] == "interface";
  EXPECT_EQ(out["curves"].size(), 10u);
  EXPECT_EQ(interface, 2);
  const CliRun m = run("mesh " + path("two.json") + " -o " + path("two.mesh.json") + " --backend exact");
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(run("verify " + path("two.mesh.json") + " --curves " + path("two.json")).code, 0);
}

TEST_F(CleanCli, OverlappingGlyphContoursCleanedMeshedAndCertified) {
  const std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (!fs::exists(font)) GTEST_SKIP() << font << " missing (fonts-dejavu-core, scripts/setup.sh)";
  // Ccedilla: the cedilla overlaps the C on purpose.
  ASSERT_EQ(run("import font " + font + " --glyph Ccedilla -o " + path("g.json")).code, 0);
  EXPECT_EQ(run("mesh " + path("g.json") + " -o " + path("m.json")).code, 3) << "refused before the clean-up";
  const CliRun r = run("clean " + path("g.json") + " -o " + path("c.json") + " --log " + path("l.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto k = kinds(nlohmann::json::parse(slurp(path("l.json"))));
  EXPECT_GT(k.at("union_dropped"), 0);
  const CliRun m = run("mesh " + path("c.json") + " -o " + path("m.json") + " --backend exact");
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(run("verify " + path("m.json") + " --curves " + path("c.json")).code, 0);
}

TEST_F(CleanCli, BadInputRefused) {
  EXPECT_EQ(run("clean").code, 2);
  EXPECT_EQ(run("clean " + write("a.json", "[]") ).code, 2) << "missing -o";
  const CliRun missing = run("clean " + path("nope.json") + " -o " + path("o.json"));
  EXPECT_EQ(missing.code, 5) << missing.output;
  const CliRun bad = run("clean " + write("bad.json", "{\"format\": 1") + " -o " + path("o.json"));
  EXPECT_EQ(bad.code, 3) << bad.output;
  EXPECT_NE(bad.output.find("bad.json"), std::string::npos);
  // Only a point: nothing left, nothing written.
  const CliRun empty = run("clean " + write("pt.json", R"([{"type": "BezierCurve", "poles": [[1, 1], [1, 1]]}])") +
                           " -o " + path("o.json"));
  EXPECT_EQ(empty.code, 3) << empty.output;
  EXPECT_FALSE(fs::exists(path("o.json")));
}

TEST_F(CleanCli, RationalArcsApproximatedMeshedAndCertified) {
  // A circle (four quarter arcs) and a path closed by a half-circle arc
  // (two pieces): six rational quadratics, all replaced by cubic chains.
  const std::string svg = write("arcs.svg",
      "<svg xmlns='http://www.w3.org/2000/svg'><circle cx='20' cy='0' r='5'/>"
      "<path d='M 0 0 L 10 0 A 5 5 0 0 1 0 0 Z'/></svg>");
  const CliRun r = run("clean " + svg + " -o " + path("a.json") + " --log " + path("a.log") + " --rational approximate");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6 x rational_approximated"), std::string::npos) << r.output;
  const auto log = nlohmann::json::parse(slurp(path("a.log")));
  EXPECT_EQ(log["counts"]["rational_approximated"], 6);
  EXPECT_EQ(log["input_check_after"], "passed");
  // The tolerance: 2^-20 of the input's size (the control points' box, 25 wide).
  const double tol = 25.0 / (1 << 20);
  int approximated = 0;
  for (const auto& c : log["changes"]) {
    if (c["kind"] != "rational_approximated") continue;
    ++approximated;
    EXPECT_EQ(c["step"], "approximate");
    EXPECT_GT(c["displacement_bound"].get<double>(), 0);
    EXPECT_LE(c["displacement_bound"].get<double>(), tol);
  }
  EXPECT_EQ(approximated, 6);
  const auto out = nlohmann::json::parse(slurp(path("a.json")));
  for (const auto& c : out["curves"]) {
    EXPECT_FALSE(c.contains("weights")) << c.dump();
    EXPECT_LE(c["poles"].size(), 4u);
  }
  // Cleaning the result again (still approximate) changes nothing: it is polynomial and clean.
  const CliRun again = run("clean " + path("a.json") + " -o " + path("a2.json") + " --log " + path("a2.log") +
                           " --rational approximate");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(slurp(path("a2.json")), slurp(path("a.json")));
  EXPECT_TRUE(nlohmann::json::parse(slurp(path("a2.log")))["changes"].empty());
  const CliRun m = run("mesh " + path("a.json") + " -o " + path("m.json") + " --backend exact");
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(run("verify " + path("m.json") + " --curves " + path("a.json")).code, 0);
  const CliRun mf = run("mesh " + path("a.json") + " -o " + path("mf.json") + " --backend float");
  if (mf.code == 0)
    EXPECT_EQ(run("verify " + path("mf.json") + " --curves " + path("a.json") + " --conformance rounded").code, 0);
  else EXPECT_EQ(mf.code, 4) << "a meshing step may fail on float, the input never: " << mf.output;
  // Kept (the default): the rational arcs stay, the same as --rational keep byte for byte.
  ASSERT_EQ(run("clean " + svg + " -o " + path("k1.json")).code, 0);
  ASSERT_EQ(run("clean " + svg + " -o " + path("k2.json") + " --rational keep").code, 0);
  EXPECT_EQ(slurp(path("k1.json")), slurp(path("k2.json")));
  int rational = 0;
  const auto kept = nlohmann::json::parse(slurp(path("k1.json")));
  for (const auto& c : kept["curves"]) rational += c.contains("weights");
  EXPECT_EQ(rational, 6);
}

TEST_F(CleanCli, RationalKeepIsTheDefaultAndLeavesAFixtureUnchanged) {
  const std::string fx = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/rational_hole_near_arc.json";
  ASSERT_EQ(run("clean " + fx + " -o " + path("d.json") + " --log " + path("d.log")).code, 0);
  ASSERT_EQ(run("clean " + fx + " -o " + path("k.json") + " --rational keep").code, 0);
  EXPECT_EQ(slurp(path("d.json")), slurp(path("k.json")));
  EXPECT_TRUE(nlohmann::json::parse(slurp(path("d.log")))["changes"].empty());
  // The fixture passes the check, so its curves come back as they are: the arc with weights 1, 10, 1.
  const auto in = nlohmann::json::parse(slurp(fx)), out = nlohmann::json::parse(slurp(path("k.json")));
  ASSERT_EQ(in["curves"].size(), out["curves"].size());
  for (std::size_t i = 0; i < in["curves"].size(); ++i) {
    EXPECT_EQ(in["curves"][i]["id"], out["curves"][i]["id"]);
    EXPECT_EQ(in["curves"][i]["poles"], out["curves"][i]["poles"]);
    EXPECT_EQ(in["curves"][i].value("weights", nlohmann::json()), out["curves"][i].value("weights", nlohmann::json()));
  }
  // Approximated: no weights left, certified by the clean-up's own check.
  const CliRun a = run("clean " + fx + " -o " + path("a.json") + " --rational approximate");
  ASSERT_EQ(a.code, 0) << a.output;
  const auto approximated = nlohmann::json::parse(slurp(path("a.json")));
  EXPECT_FALSE(approximated["curves"].empty());
  for (const auto& c : approximated["curves"]) EXPECT_FALSE(c.contains("weights"));
}

TEST_F(CleanCli, RationalOptionUsageErrors) {
  const std::string fx = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/rational_hole_near_arc.json";
  const CliRun bogus = run("clean " + fx + " -o " + path("o.json") + " --rational bogus");
  EXPECT_EQ(bogus.code, 2);
  EXPECT_NE(bogus.output.find("--rational needs keep or approximate"), std::string::npos) << bogus.output;
  EXPECT_EQ(run("clean " + fx + " -o " + path("o.json") + " --rational").code, 2);
  EXPECT_FALSE(fs::exists(path("o.json")));
}
