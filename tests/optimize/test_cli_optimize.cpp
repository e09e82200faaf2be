// `bguard optimize` and `bguard mesh --optimize` on the command line: the
// output certified by `bguard verify`; bad input refused with the documented
// exit code, a message naming the problem, and no output file (docs/cli.md).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/curve_io.hpp"
#include "core/mesh_io.hpp"
#include "datasets_gen/datasets.hpp"

namespace {

namespace fs = std::filesystem;
using namespace bguard;

struct CliRun {
  int code = -1;
  std::string output;
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(BGUARD_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

class OptimizeCli : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("bguard_opt_cli_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  /// Curves of a generated C instance written to `name`.
  std::string curves(const std::string& name, int degree, std::size_t index = 0) {
    gen::GenParams p;
    p.dataset = "C";
    p.count = index + 1;
    p.curves = 8;
    p.degree = degree;
    EXPECT_EQ(gen::validate(p), "");
    std::ofstream(path(name)) << curves_to_json(gen::generate_instance(p, index).set);
    return path(name);
  }
  std::string mesh(const std::string& curves_file, const std::string& name, const std::string& backend) {
    const CliRun r = run("mesh " + curves_file + " -o " + path(name) + " --backend " + backend);
    EXPECT_EQ(r.code, 0) << r.output;
    return path(name);
  }
};

TEST_F(OptimizeCli, OptimizedMeshesAreCertifiedByVerify) {
  const std::string c = curves("c.json", 3);
  for (const std::string backend : {"exact", "float"}) {
    const std::string m = mesh(c, "m_" + backend + ".json", backend);
    const std::string out = path("o_" + backend + ".json"), stats = path("s_" + backend + ".json");
    const CliRun r = run("optimize " + m + " --curves " + c + " -o " + out + " --stats " + stats);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("min scaled Jacobian"), std::string::npos) << r.output;
    const CliRun v = run("verify " + out + " --curves " + c + (backend == "float" ? " --conformance rounded" : ""));
    EXPECT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("CERTIFIED"), std::string::npos) << v.output;
    // The output keeps the input's number kind.
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(backend == "float" ? "\"numbers\": \"double\"" : "\"numbers\": \"exact\""), std::string::npos);
    const auto j = nlohmann::json::parse(std::ifstream(stats));
    EXPECT_EQ(j["format"], "bguard-optimize-stats");
    EXPECT_EQ(j["outcome"], "success");
    EXPECT_GT(j["quality_after"]["min_scaled_jacobian"].get<double>(), j["quality_before"]["min_scaled_jacobian"].get<double>());
    EXPECT_GT(j["geometric"]["steps_accepted"].get<int>(), 0);
  }
}

TEST_F(OptimizeCli, KeepStraightAndIterations) {
  const std::string c = curves("c.json", 2);
  const std::string m = mesh(c, "m.json", "exact");
  const CliRun r = run("optimize " + m + " --curves " + c + " -o " + path("o.json") + " --keep-straight --iterations 5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(run("verify " + path("o.json") + " --curves " + c).code, 0);
}

TEST_F(OptimizeCli, TargetLengthAndAdaptiveRemeshAndAreCertified) {
  const std::string c = curves("c.json", 3);
  for (const std::string backend : {"exact", "float"}) {
    const std::string m = mesh(c, "m_" + backend + ".json", backend);
    for (const std::string sizing : {"--target-length 0.2", "--adaptive 0.05,0.4"}) {
      const std::string out = path("o.json"), stats = path("s.json");
      const CliRun r = run("optimize " + m + " --curves " + c + " -o " + out + " --stats " + stats + " " + sizing +
                           " --remesh-iterations 3 --iterations 10 --progress");
      ASSERT_EQ(r.code, 0) << r.output;
      EXPECT_NE(r.output.find("[optimize] iteration 3:"), std::string::npos) << r.output;  // progress
      EXPECT_NE(r.output.find("combinatorial: 3 iterations"), std::string::npos) << r.output;
      const CliRun v = run("verify " + out + " --curves " + c + (backend == "float" ? " --conformance rounded" : ""));
      EXPECT_EQ(v.code, 0) << sizing << " " << backend << "\n" << v.output;
      const auto j = nlohmann::json::parse(std::ifstream(stats));
      EXPECT_EQ(j["combinatorial"]["ran"], true);
      EXPECT_EQ(j["combinatorial"]["iterations"], 3);
      const auto& ops = j["operations"];
      EXPECT_GT(ops["split"]["done"].get<int>() + ops["collapse"]["done"].get<int>() + ops["flip"]["done"].get<int>(), 0);
      EXPECT_EQ(j["quality_after"]["elements"].get<std::size_t>(), read_mesh(out).triangles.size());
      EXPECT_TRUE(j["ms"].contains("combinatorial"));
    }
  }
  const CliRun bad = run("optimize " + mesh(c, "m.json", "exact") + " --curves " + c + " -o " + path("x.json") +
                         " --target-length 1 --remesh-iterations -1");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(OptimizeCli, MeshStageAfterStep5) {
  const std::string c = curves("c.json", 3);
  for (const std::string backend : {"exact", "float"}) {
    const std::string out = path("m_" + backend + ".json"), stats = path("s_" + backend + ".json");
    const CliRun r = run("mesh " + c + " -o " + out + " --backend " + backend + " --optimize default --stats " + stats);
    ASSERT_EQ(r.code, 0) << r.output;
    const auto j = nlohmann::json::parse(std::ifstream(stats));
    bool found = false;
    for (const auto& st : j["stages"])
      if (st["key"] == "optimize") {
        found = true;
        EXPECT_EQ(st["name"], "step6_optimize");
        EXPECT_GT(st["counts"]["steps_accepted"].get<int>(), 0);
      }
    EXPECT_TRUE(found) << j.dump();
    EXPECT_TRUE(j["ms"].contains("optimize"));
    const CliRun v = run("verify " + out + " --curves " + c + (backend == "float" ? " --conformance rounded" : ""));
    EXPECT_EQ(v.code, 0) << v.output;
  }
  const CliRun bad = run("mesh " + c + " -o " + path("x.json") + " --optimize target=-1");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(OptimizeCli, BadInputIsRefusedWithoutOutput) {
  const std::string c = curves("c.json", 3), other = curves("other.json", 3, 1), c2 = curves("c2.json", 2);
  const std::string m = mesh(c, "m.json", "exact"), m2 = mesh(c2, "m2.json", "float");
  const std::string out = path("out.json");
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  // A mesh that is not certified regular: triangle 0's (unshared) interior point far away.
  Mesh<Rational> folded = read_mesh(m);
  folded.control_points[bernstein_index(3, 1, 1)].x += 1000;
  write_mesh(path("folded.json"), folded);
  const std::vector<Case> cases = {
      {m + " --curves " + other, 3, "does not belong to the curves"},
      {path("folded.json") + " --curves " + c, 3, "triangle 0 is not certified regular"},
      {m2 + " --curves " + c, 3, "degree mismatch"},
      {m + " --curves " + c + " --target-length 0", 2, "--target-length must be a positive finite number"},
      {m + " --curves " + c + " --target-length -0.5", 2, "--target-length must be a positive"},
      {m + " --curves " + c + " --target-length nan", 2, "--target-length must be a positive"},
      {m + " --curves " + c + " --adaptive 0.2,0.1", 2, "--adaptive needs"},
      {m + " --curves " + c + " --iterations -3", 2, "--iterations"},
      {m + " --curves " + path("missing.json"), 5, "missing.json"},
      {m, 2, "missing --curves"},
  };
  for (const Case& k : cases) {
    const CliRun r = run("optimize " + k.args + " -o " + out);
    EXPECT_EQ(r.code, k.code) << k.args << "\n" << r.output;
    EXPECT_NE(r.output.find(k.message), std::string::npos) << k.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << k.args;
  }
}

}  // namespace
