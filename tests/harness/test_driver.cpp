// `bguard bench` end to end (issue 5 acceptance): a worker that segfaults,
// hangs or exhausts its memory limit becomes one failure row each while the
// rest completes; SIGKILL of the driver mid-run plus a resume gives the same
// rows as an uninterrupted run; 3 shards merged equal one unsharded run
// (modulo timings); two constructions on one instance are two rows, both
// skipped on resume, and v1 rows resume as bg. Runs the real binary (fork/exec workers) on small
// fixtures so that the whole suite stays within seconds.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "harness/results.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliRun {
  int code = -1;
  std::string output;
};

CliRun bguard(const std::string& args, const std::string& env = "") {
  CliRun r;
  const std::string cmd = env + (env.empty() ? "" : " ") + BGUARD_BINARY + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

/// Rows by key, with everything that legitimately differs between two runs
/// of the same work removed: timings, worker resources, absolute paths.
std::map<std::string, json> normalized(const fs::path& dir) {
  std::map<std::string, json> out;
  for (auto r : bguard::harness::read_rows((dir / bguard::harness::kRunsFile).string())) {
    r.erase("ms");
    r.erase("worker");
    r.erase("file");
    if (r.contains("stages"))
      for (auto& st : r["stages"]) st.erase("ms");
    if (r.contains("failure") && r["failure"].is_object() && r["failure"].value("kind", "") == "timeout")
      r["failure"].erase("reason");
    out[r["key"].get<std::string>()] = r;
  }
  return out;
}

class BenchCli : public ::testing::Test {
 protected:
  static inline fs::path root;
  static inline fs::path dataset;
  static inline std::map<std::string, json> reference;  // uninterrupted, unsharded
  static constexpr const char* kArgs = " --backends exact,float --mu 1e-1,1e-2 --jobs 2 --timeout 60 --no-progress";

  static void SetUpTestSuite() {
    root = fs::temp_directory_path() / ("bguard_bench_" + std::to_string(::getpid()));
    fs::remove_all(root);
    dataset = root / "small";
    fs::create_directories(dataset);
    for (const char* f : {"authors_scurve", "authors_blob", "fig3_quadratic", "fig3_cubic", "network17", "decic"})
      fs::copy_file(fs::path(BGUARD_FIXTURES) / (std::string(f) + ".json"), dataset / (std::string(f) + ".json"));
    const CliRun r = bguard("bench run --datasets " + dataset.string() + " --out " + (root / "ref").string() + kArgs);
    ASSERT_EQ(r.code, 0) << r.output;
    reference = normalized(root / "ref");
  }
  static void TearDownTestSuite() { fs::remove_all(root); }
};

TEST_F(BenchCli, OneVerifiedRowPerRunWithContextHeader) {
  ASSERT_EQ(reference.size(), 6u * 2 * 2);
  for (const auto& [k, r] : reference) {
    EXPECT_EQ(r["outcome"], "success") << k;
    EXPECT_EQ(r["dataset"], "small");
    for (const char* f : {"instance", "backend", "mu", "counts", "verify"}) EXPECT_TRUE(r.contains(f)) << k << " " << f;
    // bguard-run v2: the variant (default construction auto, resolved to bg on polynomial input).
    const std::string backend = r["backend"].get<std::string>();
    EXPECT_EQ(r["version"], 2) << k;
    EXPECT_EQ(r["variant"], "auto/" + backend) << k;
    EXPECT_EQ(k, "small/" + r["instance"].get<std::string>() + "|auto/" + backend + "|" + r["mu"].get<std::string>());
    EXPECT_EQ(r["construction"], "auto") << k;
    EXPECT_EQ(r["construction_used"], "bg") << k;
    EXPECT_EQ(r["o_point"], "midpoint") << k;
    const json& hw = r["element_height_over_width"];
    EXPECT_EQ(hw["count"], r["counts"]["curved_elements"]) << k;
    EXPECT_GT(hw["mean"].get<double>(), 0.0) << k;
    EXPECT_GE(hw["max"].get<double>(), hw["mean"].get<double>()) << k;
    if (r.contains("mesh_file")) {
      EXPECT_NE(r["mesh_file"].get<std::string>().find(".auto." + backend + ".mu"), std::string::npos) << k;
    }
    EXPECT_TRUE(r["counts"].contains("bisections_step1") && r["counts"].contains("curved_elements"));
    EXPECT_TRUE(r["verify"].contains("min_det_lower_bound") && r["verify"].contains("degenerate_in_double"));
    if (r["backend"] == "exact") {
      EXPECT_EQ(r["verify"]["verdict"], "certified") << k;
    }
    if (r["backend"] == "float") {
      // Float meshes are held to rounded conformance; the two fixtures whose
      // rounding is exact conform exactly too (tests/fixtures/expected.json).
      EXPECT_EQ(r["verify"]["conformance_mode"], "rounded") << k;
      const std::string inst = r["instance"].get<std::string>();
      const bool exact_rounding = inst.find("authors_blob") != std::string::npos || inst.find("fig3_cubic") != std::string::npos;
      EXPECT_EQ(r["verify"]["verdict"], exact_rounding ? "certified" : "certified_rounded") << k;
    }
  }
  const auto rows = bguard::harness::read_rows((root / "ref" / "runs.jsonl").string());
  for (const char* f : {"step1", "step2", "step3", "step4", "step5", "verify"}) EXPECT_TRUE(rows[0]["ms"].contains(f)) << f;
  std::ifstream in(root / "ref" / "context.json");
  const json ctx = json::parse(in);
  for (const char* f : {"commit", "build_type", "compiler", "host", "cpu", "date", "command_line", "sessions"})
    EXPECT_TRUE(ctx.contains(f)) << f;
  EXPECT_NE(ctx["command_line"].get<std::string>().find("bench run"), std::string::npos);
}

TEST_F(BenchCli, RerunSkipsFinishedRows) {
  const fs::path out = root / "rerun";
  fs::copy(root / "ref", out, fs::copy_options::recursive);
  const CliRun r = bguard("bench run --datasets " + dataset.string() + " --out " + out.string() + kArgs);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(bguard::harness::read_rows((out / "runs.jsonl").string()).size(), reference.size());
  std::ifstream in(out / "context.json");
  EXPECT_EQ(json::parse(in)["sessions"].size(), 2u);
}

TEST_F(BenchCli, SegfaultHangAndOomBecomeOneFailureRowEach) {
  const fs::path ds = root / "faulty";
  fs::create_directories(ds);
  for (const char* f : {"fault_segv", "fault_hang", "fault_oom"})
    fs::copy_file(dataset / "authors_scurve.json", ds / (std::string(f) + ".json"));
  for (const char* f : {"fig3_cubic", "network17"}) fs::copy_file(dataset / (std::string(f) + ".json"), ds / (std::string(f) + ".json"));
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun r = bguard("bench run --datasets " + ds.string() + " --out " + (root / "faulty_out").string() +
                           " --backends float --jobs 2 --timeout 2 --memory 256M --no-progress",
                       "BGUARD_TEST_FAULT_INJECTION=1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  std::map<std::string, json> rows;
  for (auto& row : bguard::harness::read_rows((root / "faulty_out" / "runs.jsonl").string()))
    rows[row["instance"].get<std::string>()] = row;
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows["fault_segv"]["failure"]["kind"], "crash");
  EXPECT_NE(rows["fault_segv"]["failure"]["reason"].get<std::string>().find("Segmentation"), std::string::npos);
  EXPECT_EQ(rows["fault_hang"]["failure"]["kind"], "timeout");
  EXPECT_EQ(rows["fault_oom"]["failure"]["kind"], "oom") << rows["fault_oom"].dump();
  EXPECT_EQ(rows["fig3_cubic"]["outcome"], "success");
  EXPECT_EQ(rows["network17"]["outcome"], "success");
}

TEST_F(BenchCli, FaultInjectionNeedsTheTestVariable) {
  const fs::path ds = root / "notfaulty";
  fs::create_directories(ds);
  fs::copy_file(dataset / "authors_scurve.json", ds / "fault_segv.json");
  const CliRun r = bguard("bench run --datasets " + ds.string() + " --out " + (root / "notfaulty_out").string() +
                       " --backends float --no-progress");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(bguard::harness::read_rows((root / "notfaulty_out" / "runs.jsonl").string()).at(0)["outcome"], "success");
}

TEST_F(BenchCli, SigkillMidRunThenResumeGivesTheSameRows) {
  // 6 instances x 2 backends x 3 mu = 36 runs; the driver is killed once 4
  // rows are on disk (checked below to be mid-run). Generous timeout: under
  // load a slow run must not turn into a timeout row in one run only.
  const fs::path ds = root / "killme";
  fs::copy(dataset, ds);
  const std::string args = "bench run --datasets " + ds.string() + " --out " + (root / "killed").string() +
                           " --backends exact,float --mu 1e-1,1e-2,1e-3 --jobs 2 --timeout 120 --no-progress";
  const std::string env = "";
  const CliRun full = bguard("bench run --datasets " + ds.string() + " --out " + (root / "unkilled").string() +
                                 " --backends exact,float --mu 1e-1,1e-2,1e-3 --jobs 2 --timeout 120 --no-progress");
  ASSERT_EQ(full.code, 0) << full.output;
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<std::string> a{BGUARD_BINARY, "bench", "run", "--datasets", ds.string(), "--out", (root / "killed").string(),
                               "--backends", "exact,float", "--mu", "1e-1,1e-2,1e-3", "--jobs", "2", "--timeout", "120",
                               "--no-progress"};
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(BGUARD_BINARY, argv.data());
    ::_exit(127);
  }
  // Kill once some rows are on disk (but the hanging run is still in flight).
  const auto runs = (root / "killed" / "runs.jsonl").string();
  for (int i = 0; i < 200; ++i) {
    if (bguard::harness::read_rows(runs).size() >= 4) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  const std::size_t before = bguard::harness::read_rows(runs).size();
  EXPECT_LT(before, 36u) << "killed before the end";
  const CliRun resumed = bguard(args, env);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  std::ifstream in(root / "killed" / "context.json");
  const json ctx = json::parse(in);
  EXPECT_EQ(ctx["sessions"].back()["options"]["resumed_rows"], before) << "the resume skipped the finished rows";
  EXPECT_EQ(ctx["sessions"].size(), 2u);
  EXPECT_EQ(normalized(root / "killed"), normalized(root / "unkilled"));
}

TEST_F(BenchCli, ThreeShardsMergedEqualOneUnshardedRun) {
  std::string parts;
  std::size_t sum = 0;
  for (int k = 1; k <= 3; ++k) {
    const fs::path out = root / ("shard" + std::to_string(k));
    const CliRun r = bguard("bench run --datasets " + dataset.string() + " --out " + out.string() + " --shard " +
                         std::to_string(k) + "/3" + kArgs);
    ASSERT_EQ(r.code, 0) << r.output;
    sum += normalized(out).size();
    parts += " " + out.string();
  }
  EXPECT_EQ(sum, reference.size()) << "shards are disjoint and cover everything";
  const CliRun m = bguard("bench merge --out " + (root / "merged").string() + parts);
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(normalized(root / "merged"), reference);
  std::ifstream in(root / "merged" / "context.json");
  EXPECT_EQ(json::parse(in)["merged_from"].size(), 3u);
  // Saved meshes travel with the merge.
  for (const auto& [k, r] : normalized(root / "merged"))
    if (r.contains("mesh_file")) {
      EXPECT_TRUE(fs::exists(root / "merged" / r["mesh_file"].get<std::string>())) << k;
    }
}

TEST_F(BenchCli, TwoConstructionsGiveTwoRowsAndResumeSkipsBoth) {
  const fs::path ds = root / "two";
  fs::create_directories(ds);
  fs::copy_file(dataset / "authors_blob.json", ds / "authors_blob.json");
  const fs::path out = root / "two_out";
  const std::string args = "bench run --datasets " + ds.string() + " --out " + out.string() +
                           " --constructions bg,rbg --backends exact --mu 1e-2 --jobs 2 --timeout 60 --no-progress";
  const CliRun r = bguard(args);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = normalized(out);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_TRUE(rows.count("two/authors_blob|bg/exact|1e-2"));
  ASSERT_TRUE(rows.count("two/authors_blob|rbg/exact|1e-2"));
  const json& bg = rows.at("two/authors_blob|bg/exact|1e-2");
  const json& rbg = rows.at("two/authors_blob|rbg/exact|1e-2");
  EXPECT_EQ(bg["construction"], "bg");
  EXPECT_EQ(bg["construction_used"], "bg");
  EXPECT_EQ(bg["outcome"], "success");
  EXPECT_EQ(rbg["construction"], "rbg");
  EXPECT_EQ(rbg["variant"], "rbg/exact");
  EXPECT_EQ(rbg["o_point"], "midpoint");
  // rbg meshes polynomial curves too (unit weights), certified.
  EXPECT_EQ(rbg["outcome"], "success");
  EXPECT_EQ(rbg["construction_used"], "rbg");
  EXPECT_EQ(rbg["verify"]["verdict"], "certified");
  EXPECT_EQ(bg["verify"]["verdict"], "certified");
  const CliRun again = bguard(args);
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(normalized(out), rows);
  std::ifstream in(out / "context.json");
  const json ctx = json::parse(in);
  ASSERT_EQ(ctx["sessions"].size(), 2u);
  EXPECT_EQ(ctx["sessions"][1]["options"]["resumed_rows"], 2);
  EXPECT_EQ(ctx["sessions"][1]["options"]["constructions"], json::array({"bg", "rbg"}));
  EXPECT_EQ(ctx["sessions"][1]["options"]["variants"], json::array({"bg/exact|1e-2", "rbg/exact|1e-2"}));
}

TEST_F(BenchCli, VersionOneRowsResumeAsBg) {
  const fs::path ds = root / "old";
  fs::create_directories(ds);
  fs::copy_file(dataset / "fig3_cubic.json", ds / "fig3_cubic.json");
  const fs::path out = root / "old_out";
  fs::create_directories(out);
  std::ofstream(out / "runs.jsonl")
      << R"({"format":"bguard-run","version":1,"key":"old/fig3_cubic|exact|1e-2","dataset":"old","instance":"fig3_cubic","backend":"exact","mu":"1e-2","outcome":"success"})"
      << "\n";
  const CliRun r = bguard("bench run --datasets " + ds.string() + " --out " + out.string() +
                          " --constructions bg --backends exact,float --no-progress");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = normalized(out);
  ASSERT_EQ(rows.size(), 2u) << "the v1 exact row counts as bg/exact; only bg/float ran";
  EXPECT_EQ(rows.at("old/fig3_cubic|bg/exact|1e-2")["version"], 1);
  EXPECT_EQ(rows.at("old/fig3_cubic|bg/float|1e-2")["version"], 2);
}

TEST(BenchUsage, UnknownConstructionListsTheValidOnes) {
  const CliRun r = bguard("bench run --datasets /tmp --out /tmp/bguard_never --constructions bg,frob");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown construction 'frob' (auto, bg, rbg, rbg-conepair, rbg-visibility)"),
            std::string::npos)
      << r.output;
  const CliRun o = bguard("bench run --datasets /tmp --out /tmp/bguard_never --o-points p1");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("unknown o-point 'p1' (midpoint, p0, below-w, below-half-w)"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists("/tmp/bguard_never/runs.jsonl"));
}

TEST(BenchUsage, BadArgumentsAreUsageErrors) {
  for (const char* a : {"bench", "bench frob", "bench run --out /tmp/x", "bench run --datasets /tmp --out /tmp/x --jobs 0",
                        "bench run --datasets /tmp --out /tmp/x --backends quad", "bench run --datasets /tmp --out /tmp/x --mu -1",
                        "bench run --datasets /tmp --out /tmp/x --shard 4/3", "bench run --datasets /tmp --out /tmp/x --memory lots",
                        "bench merge --out /tmp/x", "bench run --datasets /nonexistent/dir --out /tmp/bguard_never"}) {
    const CliRun r = bguard(a);
    EXPECT_EQ(r.code, 2) << a << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists("/tmp/bguard_never/runs.jsonl"));
}

}  // namespace
