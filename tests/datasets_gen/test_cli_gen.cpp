// bguard gen on the command line: list, generation + manifest, stats, bad arguments.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "core/file_io.hpp"
#include "tests/run_command.hpp"

namespace fs = std::filesystem;

namespace {
using bguard::test::CmdResult;
CmdResult run(const std::string& args) { return bguard::test::run_command(std::string(BGUARD_BINARY) + " gen " + args); }
fs::path tmp(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("bguard_gen_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
}  // namespace

TEST(GenCli, ListNamesEveryDataset) {
  const CmdResult r = run("--list");
  EXPECT_EQ(r.code, 0);
  for (const char* n : {"A", "B", "C", "D", "sweep-1000", "bg-fig16", "bg-fig19", "rbg-fig8", "rbg-fig9-gear", "rbg-fig10"})
    EXPECT_NE(r.output.find(n), std::string::npos) << n;
}

TEST(GenCli, WritesInstancesManifestAndStats) {
  const fs::path d = tmp("abcd");
  CmdResult r = run("ABCD --count 2 --seed 5 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* ds : {"A", "B", "C", "D"}) {
    const auto m = nlohmann::json::parse(bguard::read_file((d / ds / "manifest.json").string()));
    EXPECT_EQ(m["dataset"], ds);
    EXPECT_EQ(m["seed"], 5);
    EXPECT_EQ(m["instances"].size(), 2u);
    EXPECT_TRUE(m["instances"][0].contains("curves"));
    EXPECT_TRUE(m["instances"][0].contains("degrees"));
    EXPECT_TRUE(fs::exists(d / ds / m["instances"][1]["file"].get<std::string>()));
  }
  r = run("--stats " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 of 2 instances have corners"), std::string::npos) << r.output;  // A
  EXPECT_NE(r.output.find("0 of 2 instances have corners"), std::string::npos) << r.output;  // B
  EXPECT_NE(r.output.find("4: "), std::string::npos) << r.output;                              // D valence 4
  fs::remove_all(d);
}

TEST(GenCli, BadArgumentsFailClearly) {
  const fs::path d = tmp("bad");
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"nosuch --out " + d.string(), 2, "unknown dataset"},
      {"A --count 0 --out " + d.string(), 2, "--count"},
      {"A --degree 0 --out " + d.string(), 2, "--degree"},
      {"B --degree 1 --out " + d.string(), 2, "degree"},
      {"A --count 2", 2, "missing --out"},
      {"bg-fig16 --count 3 --out " + d.string(), 2, "fixed number"},
      {"A --count 1 --size -1 --out " + d.string(), 2, "--size"},
      {"A --count 1 --out /proc/bguard_cannot_write_here", 5, "cannot"},
      {"--stats " + d.string() + "_missing", 5, "cannot read"},
  };
  for (const auto& c : cases) {
    const CmdResult r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(d));
}
