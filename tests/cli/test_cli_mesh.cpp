// `bguard mesh` on bad input: a clear message naming the file, the curve and
// the reason, the documented exit code, no crash and no (partial) output file.
#include <gtest/gtest.h>

#include "tests/run_command.hpp"
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using CliRun = bguard::test::CmdResult;

CliRun run(const std::string& args) { return bguard::test::run_command(std::string(BGUARD_BINARY) + " " + args); }

class MeshCli : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("bguard_cli_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
  }
  /// Runs `bguard mesh` on `text` with both backends (and each of
  /// `constructions`, "" = the default); expects `code`, a message
  /// containing every string of `needles`, and no output file.
  void expect_rejected(const std::string& name, const std::string& text, int code,
                       std::initializer_list<std::string> needles,
                       std::initializer_list<std::string> constructions = {""}) {
    const std::string in = write(name, text);
    for (const std::string& construction : constructions)
    for (const char* backend : {"exact", "float"}) {
      SCOPED_TRACE(std::string(name) + " / " + backend + " / " + construction);
      const fs::path out = dir / (name + "." + backend + ".mesh.json");
      const CliRun r = run("mesh " + in + " -o " + out.string() + " --backend " + backend +
                           (construction.empty() ? "" : " --construction " + construction));
      EXPECT_EQ(r.code, code) << r.output;
      EXPECT_NE(r.output.find(in), std::string::npos) << "message names the file: " << r.output;
      for (const auto& n : needles) EXPECT_NE(r.output.find(n), std::string::npos) << "expected '" << n << "' in: " << r.output;
      EXPECT_FALSE(fs::exists(out)) << "no output on failure";
      for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temporary file";
    }
  }
};

constexpr int kInvalidInput = 3, kIo = 5, kUsage = 2;
const std::initializer_list<std::string> kRbgConstructions = {"rbg", "rbg-conepair", "rbg-visibility"};

TEST_F(MeshCli, MalformedJson) { expect_rejected("malformed.json", "[{\"type\": ", kInvalidInput, {"malformed JSON"}); }

TEST_F(MeshCli, EmptyFile) { expect_rejected("empty.json", "  \n", kInvalidInput, {"empty file"}); }

TEST_F(MeshCli, WrongTypes) {
  expect_rejected("types.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1, "one"]], "curve_id": "c7"}])",
                  kInvalidInput, {"curve 0 (id \"c7\")", "pole 1.y", "not an exact rational"});
  expect_rejected("types2.json", R"({"format": "bguard-curves", "version": 1, "curves": [{"poles": {"x": 1}}]})",
                  kInvalidInput, {"curve 0", "must be an array"});
}

TEST_F(MeshCli, NanAndInfinity) {
  expect_rejected("nan.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1, NaN]]}])", kInvalidInput,
                  {"malformed JSON"});
  expect_rejected("nanstr.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1, "nan"]]}])", kInvalidInput,
                  {"curve 0", "not an exact rational"});
  expect_rejected("inf.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 1e999]]}])", kInvalidInput,
                  {"malformed JSON", "overflow"});
}

TEST_F(MeshCli, DegreeZero) {
  expect_rejected("deg0.json", R"([{"type": "BezierCurve", "poles": [[1, 1]], "curve_id": "dot"}])", kInvalidInput,
                  {"curve 0 (id \"dot\")", "degree 0"});
}

TEST_F(MeshCli, CoincidentControlPointsMakeTheCurveIrregular) {
  expect_rejected("coincident.json",
                  R"([{"type": "BezierCurve", "poles": [[0, 0], [2, 0], [3, 1]]},
                      {"type": "BezierCurve", "poles": [[5, 5], [5, 5], [6, 7], [8, 5]], "curve_id": "bad"}])",
                  kInvalidInput, {"curve 1 (id \"bad\")", "irregular"});
}

TEST_F(MeshCli, IntersectingCurves) {
  expect_rejected("cross.json",
                  R"([{"type": "Line", "start": [0, 0], "end": [2, 2], "curve_id": "a"},
                      {"type": "Line", "start": [0, 2], "end": [2, 0], "curve_id": "b"}])",
                  kInvalidInput, {"curve 0 (id \"a\")", "curve 1 (id \"b\")", "intersect"});
}

TEST_F(MeshCli, ZeroAngleCorner) {
  expect_rejected("zero_angle.json",
                  R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 0], [2, 1]], "curve_id": "a"},
                      {"type": "BezierCurve", "poles": [[0, 0], [2, 0], [3, -1]], "curve_id": "b"}])",
                  kInvalidInput, {"curve 0 (id \"a\")", "curve 1 (id \"b\")", "angle"});
}

TEST_F(MeshCli, CoordinatesNear1e300) {
  expect_rejected("huge.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1e300, 1]]}])", kInvalidInput,
                  {"curve 0", "admissible coordinate range"});
  expect_rejected("tiny.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 1e-300]]}])", kInvalidInput,
                  {"curve 0", "admissible coordinate range"});
}

TEST_F(MeshCli, RationalCurvesAreRefusedByTheBgConstructionOnly) {
  const std::string arc =
      R"([{"type": "RationalBezier", "poles": [[0, 0], [1, 1], [2, 0]], "weights": [1, 2, 1], "curve_id": "arc"}])";
  // bg (BG 2020) is polynomial: a clear refusal naming the curve, no output.
  const std::string in = write("rational.json", arc);
  const fs::path out = dir / "rational.mesh.json";
  for (const char* b : {"exact", "float"}) {
    const CliRun r = run("mesh " + in + " -o " + out.string() + " --construction bg --backend " + b);
    EXPECT_EQ(r.code, kInvalidInput) << r.output;
    for (const char* want : {"curve 0 (id \"arc\")", "rational curve", "construction bg"})
      EXPECT_NE(r.output.find(want), std::string::npos) << want << " in " << r.output;
    EXPECT_FALSE(fs::exists(out));
    // auto resolves to rbg for rational input; the result is certified.
    const CliRun ok = run("mesh " + in + " -o " + out.string() + " --backend " + b);
    ASSERT_EQ(ok.code, 0) << ok.output;
    EXPECT_NE(ok.output.find(std::string("rbg/") + b), std::string::npos) << ok.output;
    EXPECT_NE(ok.output.find("degree 3 rational"), std::string::npos) << ok.output;
    const CliRun v = run("verify " + out.string() + " --curves " + in +
                         (std::string(b) == "float" ? " --conformance rounded" : ""));
    EXPECT_EQ(v.code, 0) << v.output;
    fs::remove(out);
  }
}

TEST_F(MeshCli, BadRationalInputIsRefusedNamingTheCurve) {
  struct Case {
    const char* name;
    const char* weights;
    const char* want;
  };
  for (const Case& c : {Case{"zero", "[1, 0, 1]", "weight 1 = 0 is not positive"},
                        Case{"negative", "[1, -2, 1]", "weight 1 = -2 is not positive"},
                        Case{"count", "[1, 2]", "has 2 weights for 3 poles"},
                        Case{"nan", "[1, \"nan\", 1]", "weight 1"},
                        Case{"inf", "[1, \"inf\", 1]", "arc"}}) {
    const std::string text = std::string(R"([{"type": "RationalBezier", "poles": [[0, 0], [1, 1], [2, 0]], "weights": )") +
                             c.weights + R"(, "curve_id": "arc"}])";
    expect_rejected(std::string(c.name) + ".json", text, kInvalidInput, {"arc", c.want}, kRbgConstructions);
  }
  // An irregular rational curve (coincident poles at its start) is refused by the Sec. 3.1 checks.
  expect_rejected("irregular.json",
                  R"([{"type": "RationalBezier", "poles": [[0, 0], [0, 0], [2, 0]], "weights": [1, 3, 1], "curve_id": "arc"}])",
                  kInvalidInput, {"curve 0 (id \"arc\")", "irregular"}, kRbgConstructions);
  // Two rational arcs leaving a shared point in the same direction: a
  // zero-angle corner (RBG Sec. 4, input assumption 3), named with both curves.
  expect_rejected("zero_angle_rational.json",
                  R"([{"type": "RationalBezier", "poles": [[0, 0], [1, 0], [2, 1]], "weights": [1, 2, 1], "curve_id": "a"},
                      {"type": "RationalBezier", "poles": [[0, 0], [2, 0], [3, -1]], "weights": [1, "1/3", 1], "curve_id": "b"}])",
                  kInvalidInput, {"curve 0 (id \"a\")", "curve 1 (id \"b\")", "angle"}, kRbgConstructions);
}

TEST_F(MeshCli, ConstructionAndOPointAreValidated) {
  const std::string in = write("line.json", R"([{"type": "Line", "start": [0, 0], "end": [1, 1]}])");
  const std::string out = (dir / "o.json").string();
  EXPECT_EQ(run("mesh " + in + " -o " + out + " --construction quadratic").code, kUsage);
  EXPECT_EQ(run("mesh " + in + " -o " + out + " --o-point centre").code, kUsage);
  const CliRun r = run("mesh " + in + " -o " + out + " --construction rbg --o-point p0");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rbg/exact+o=p0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("degree 1,"), std::string::npos) << r.output;  // polynomial input stays polynomial
}

// --step3 (issue 12): bad values are usage errors (exit 2) with the reason
// and no output; cdt names itself in the variant and writes the step's
// counters into the stats.
TEST_F(MeshCli, Step3IsValidatedAndRecorded) {
  const std::string in = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/fig3_cubic.json";
  const std::string out = (dir / "o.json").string(), stats = (dir / "o.stats.json").string();
  for (const char* bad : {"cdt:45", "cdt:0", "cdt:20,-1", "ruppert", "cdt:x"}) {
    const CliRun r = run("mesh " + in + " -o " + out + " --step3 " + bad);
    EXPECT_EQ(r.code, kUsage) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("step 3"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  for (const char* backend : {"exact", "float"}) {
    const CliRun r = run("mesh " + in + " -o " + out + " --backend " + backend + " --step3 cdt:25 --stats " + stats);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(std::string("+step3=cdt:25,0")), std::string::npos) << r.output;
    std::ifstream s(stats);
    const auto j = nlohmann::json::parse(s);
    EXPECT_EQ(j["step3"], "cdt:25,0");
    bool found = false;
    for (const auto& st : j["stages"])
      if (st["key"] == "step3") {
        found = true;
        EXPECT_GT(st["counts"]["steiner_points"].get<int>(), 0) << st.dump();
        EXPECT_EQ(st["counts"]["refused_unreached"].get<int>(), 0) << st.dump();
      }
    EXPECT_TRUE(found);
  }
}

TEST_F(MeshCli, UnreadablePathIsAnIoError) {
  const CliRun r = run("mesh " + (dir / "missing.json").string() + " -o " + (dir / "out.json").string());
  EXPECT_EQ(r.code, kIo) << r.output;
  EXPECT_NE(r.output.find("missing.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST_F(MeshCli, UnwritableOutputIsAnIoErrorWithNoPartialFile) {
  const std::string in = write("ok.json", R"([{"type": "Line", "start": [0, 0], "end": [1, 1]}])");
  const CliRun r = run("mesh " + in + " -o /nonexistent/dir/out.json");
  EXPECT_EQ(r.code, kIo) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/dir/out.json"), std::string::npos);
}

TEST_F(MeshCli, UsageErrors) {
  EXPECT_EQ(run("mesh").code, kUsage);
  EXPECT_EQ(run("mesh x.json").code, kUsage);  // no -o
  EXPECT_EQ(run("mesh x.json -o y.json --backend quantum").code, kUsage);
  EXPECT_EQ(run("mesh x.json -o y.json --mu -1").code, kUsage);
  EXPECT_EQ(run("frobnicate").code, kUsage);
}

TEST_F(MeshCli, SuccessWritesMeshAndStats) {
  const std::string in = write("ok.json", R"([{"type": "BezierCurve", "poles": [[0, 0], [1, 2], [3, -1], [4, 1]]}])");
  for (const char* backend : {"exact", "float"}) {
    const fs::path out = dir / (std::string(backend) + ".json"), stats = dir / (std::string(backend) + ".stats.json");
    const CliRun r = run("mesh " + in + " -o " + out.string() + " --backend " + backend + " --stats " + stats.string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out));
    std::ifstream s(stats);
    const std::string text((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"outcome\": \"success\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"curved_elements\": 2"), std::string::npos) << text;
    // The mesh certifies.
    const CliRun v = run("verify " + out.string() + " --curves " + in);
    EXPECT_EQ(v.code, 0) << v.output;
  }
}

}  // namespace

// Found by scripts/fuzz_mesh.py (session 2). Each was a wrong or unhelpful
// answer on a valid or borderline input.
TEST_F(MeshCli, CoordinateRangeIsExactAndTheMessageShowsTheValue) {
  // The exact powers of ten 10^-100 and 10^100 are inside the range (the
  // doubles 1e-100 and 1e100 too); the message shows the value, not digits.
  const std::string ok = write("pq.json", R"({"format": "bguard-curves", "version": 1, "curves": [{"id": "a",
    "poles": [["0", "1/10000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"],
              ["10000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000", "1"]]}]})");
  for (const char* backend : {"exact", "float"})
    EXPECT_EQ(run("mesh " + ok + " -o " + (dir / "pq.mesh.json").string() + " --backend " + backend).code, 0) << backend;
  expect_rejected("big.json", R"([{"type": "BezierCurve", "poles": [[1e200, 0], [1, 1]]}])", kInvalidInput,
                  {"pole 0.x = 1e+200 is outside"});
  expect_rejected("small.json", R"([{"type": "BezierCurve", "poles": [[1e-200, 0], [1, 1]]}])", kInvalidInput,
                  {"pole 0.x = 1e-200 is outside"});
}

TEST_F(MeshCli, PinchedClosedDomainIsNamedAsSuch) {
  // Two triangles of lines sharing the vertex (0, 0): closed loops that touch.
  expect_rejected("pinched.json", R"({"format": "bguard-curves", "version": 1, "domain": "closed", "curves": [
    {"id": "a0", "poles": [[0, 0], [1, 1]]}, {"id": "a1", "poles": [[1, 1], [-1, 1]]}, {"id": "a2", "poles": [[-1, 1], [0, 0]]},
    {"id": "b0", "poles": [[0, 0], [-1, -1]]}, {"id": "b1", "poles": [[-1, -1], [1, -1]]}, {"id": "b2", "poles": [[1, -1], [0, 0]]}]})",
                  kInvalidInput, {"4 boundary curve ends meet at", "pinched domain"});
}

TEST_F(MeshCli, UncertifiableSeparationIsNotCalledAnIntersection) {
  // The parabola y = x^2 + 1 touches the line y = 1 at its apex: the exact
  // check can neither certify separation nor exhibit a crossing, and the
  // message must say exactly that (it used to claim "intersect").
  expect_rejected("touch.json", R"({"format": "bguard-curves", "version": 1, "curves": [
    {"id": "A", "poles": [[-1, 2], [0, 0], [1, 2]]}, {"id": "B", "poles": [[-1, 1], [1, 1]]}]})",
                  kInvalidInput, {"curve 0 (id \"A\") and curve 1 (id \"B\") could not be certified disjoint", "--no-input-check"});
}

TEST_F(MeshCli, VerifyAcceptsTheDomainOverrideOfMesh) {
  // A closed-domain file meshed with --domain bbox: verify needs the same --domain.
  const std::string in = write("closed.json", R"({"format": "bguard-curves", "version": 1, "domain": "closed", "curves": [
    {"id": "b", "poles": [[0, 0], [2, 0]]}, {"id": "r", "poles": [[2, 0], [1, 2]]}, {"id": "l", "poles": [[1, 2], [0, 0]]}]})");
  const std::string out = (dir / "bbox.mesh.json").string();
  ASSERT_EQ(run("mesh " + in + " -o " + out + " --domain bbox").code, 0);
  const CliRun plain = run("verify " + out + " --curves " + in);
  EXPECT_EQ(plain.code, 1) << plain.output;
  EXPECT_NE(plain.output.find("domain_mode"), std::string::npos) << plain.output;
  EXPECT_NE(plain.output.find("--domain"), std::string::npos) << plain.output;
  const CliRun same = run("verify " + out + " --curves " + in + " --domain bbox");
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_EQ(run("verify " + out + " --curves " + in + " --domain sideways").code, kUsage);
}

TEST_F(MeshCli, MemoryBudgetFailsTheRunningStepCleanly) {
  // Exact constructions of extreme inputs need gigabytes; beyond the budget
  // the running step fails (exit 4, reason, no output) instead of the OOM
  // killer or GMP's abort. 1 MiB is below any process: the first check fails.
  const std::string in = std::string(BGUARD_SOURCE_DIR) + "/tests/fixtures/spiral.json";
  for (const char* backend : {"exact", "float"}) {
    const fs::path out = dir / (std::string(backend) + ".mem.json");
    const CliRun r = run("mesh " + in + " -o " + out.string() + " --backend " + backend + " --max-memory 1M");
    EXPECT_EQ(r.code, 4) << r.output;
    EXPECT_NE(r.output.find("memory budget of 0.0 GiB (--max-memory) is exceeded"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(run("mesh " + in + " -o " + (dir / "x.json").string() + " --max-memory lots").code, kUsage);
}
