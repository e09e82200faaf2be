// bguard gen clipart and clipart-like on the command line: a directory of
// good and hostile SVG files becomes instances plus one manifest row per
// file (a bad file is a row with its reason, never a crash); the
// clipart-like manifest records every defect and `bguard clean` logs it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/file_io.hpp"
#include "tests/run_command.hpp"

namespace fs = std::filesystem;

namespace {
using bguard::test::CmdResult;
CmdResult run(const std::string& args) { return bguard::test::run_command(std::string(BGUARD_BINARY) + " " + args); }
fs::path tmp(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("bguard_clipart_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
const char* kHead = "<svg xmlns='http://www.w3.org/2000/svg' xmlns:xlink='http://www.w3.org/1999/xlink'>";
/// Instance `file` of the output `out` meshes on the exact backend and the
/// verifier certifies the mesh.
void expect_certified_mesh(const fs::path& out, const std::string& file) {
  const CmdResult mr = run("mesh " + (out / file).string() + " -o " + (out / "m.json").string() + " --backend exact");
  ASSERT_EQ(mr.code, 0) << file << ": " << mr.output;
  const CmdResult vr = run("verify " + (out / "m.json").string() + " --curves " + (out / file).string());
  EXPECT_EQ(vr.code, 0) << file << ": " << vr.output;
}

}  // namespace

TEST(GenClipartCli, GoodAndBadFilesBecomeRows) {
  const fs::path src = tmp("src"), out = tmp("out");
  fs::create_directories(src / "sub");
  // Two overlapping squares (one shape, nonzero): cleaned to their union.
  write(src / "squares.svg", std::string(kHead) + "<path d='M 0 0 H 4 V 4 H 0 Z M 2 2 H 6 V 6 H 2 Z'/></svg>");
  // A circle: rational arcs.
  write(src / "sub" / "circle.svg", std::string(kHead) + "<circle cx='0' cy='0' r='5'/></svg>");
  // Same stem in another folder: a distinct instance name.
  write(src / "sub" / "squares.svg", std::string(kHead) + "<rect x='1' y='1' width='2' height='3'/></svg>");
  write(src / "trunc.svg", std::string(kHead) + "<path d='M 0 0 L 1 0 L 1 1 Z'/><g>");
  write(src / "badpath.svg", std::string(kHead) + "<path id='leaf' d='M 0 0 L 1 0 Q 1'/></svg>");
  write(src / "nan.svg", std::string(kHead) + "<path d='M 0 0 L nan 0 L 1 1 Z'/></svg>");
  write(src / "rec.svg", std::string(kHead) + "<g id='a'><circle r='1'/><use xlink:href='#a' x='3'/></g></svg>");
  write(src / "xxe.svg", "<?xml version='1.0'?><!DOCTYPE svg [<!ENTITY x SYSTEM 'file:///etc/passwd'>]>" +
                             std::string(kHead) + "<text>&x;</text></svg>");
  write(src / "strokeonly.svg", std::string(kHead) + "<path d='M 0 0 L 5 5' fill='none' stroke='black'/></svg>");
  const CmdResult r = run("gen clipart --source " + src.string() + " --out " + out.string() + " --jobs 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("files: 9; converted and cleaned: 3 (2 polynomial, 1 with rational arcs); rejected: 6"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("time per file (import + clean-up): median"), std::string::npos) << r.output;
  const auto m = nlohmann::json::parse(bguard::read_file((out / "manifest.json").string()));
  EXPECT_EQ(m["format"], "bguard-clipart-manifest");
  ASSERT_EQ(m["files"].size(), 9u);
  std::map<std::string, std::string> status, cls;
  for (const auto& e : m["files"]) {
    const std::string name = fs::path(e["source"].get<std::string>()).lexically_relative(src).string();
    status[name] = e["status"];
    if (e["status"] != "ok") {
      cls[name] = e["reason_class"];
      // The reason names the file.
      EXPECT_NE(e["reason"].get<std::string>().find(name.substr(name.find('/') + 1)), std::string::npos) << e.dump();
    }
  }
  EXPECT_EQ(status["squares.svg"], "ok");
  EXPECT_EQ(status["sub/circle.svg"], "ok");
  EXPECT_EQ(status["sub/squares.svg"], "ok");
  EXPECT_EQ(cls["trunc.svg"], "malformed XML");
  EXPECT_EQ(cls["strokeonly.svg"], "nothing to import (no filled shape)");
  EXPECT_EQ(cls.count("badpath.svg"), 1u);
  EXPECT_EQ(cls.count("nan.svg"), 1u);
  EXPECT_EQ(cls.count("rec.svg"), 1u);
  EXPECT_EQ(cls.count("xxe.svg"), 1u);
  // The union of the squares: 8 corner-to-corner pieces of the outline, 1 changed loop.
  const auto poly = nlohmann::json::parse(bguard::read_file((out / "poly" / "manifest.json").string()));
  EXPECT_EQ(poly["dataset"], "clipart-poly");
  ASSERT_EQ(poly["instances"].size(), 2u);
  EXPECT_EQ(poly["instances"][0]["file"], "squares.json");
  EXPECT_EQ(poly["instances"][0]["curves"], 8u);
  EXPECT_EQ(poly["instances"][1]["file"], "squares_2.json");
  const auto rat = nlohmann::json::parse(bguard::read_file((out / "rational" / "manifest.json").string()));
  ASSERT_EQ(rat["instances"].size(), 1u);
  EXPECT_EQ(rat["instances"][0]["rational"], true);
  // Arcs kept (the default): nothing approximated.
  EXPECT_EQ(m["arcs"], "keep");
  EXPECT_EQ(m["summary"]["approximated_arcs"], 0u);
  EXPECT_FALSE(rat["instances"][0].contains("approximated_arcs"));
  // Every written instance meshes and is certified (exact).
  for (const char* f : {"poly/squares.json", "poly/squares_2.json", "rational/circle.json"}) expect_certified_mesh(out, f);
  fs::remove_all(src);
  fs::remove_all(out);
}

TEST(GenClipartCli, ArcsApproximatedBecomePolynomialInstances) {
  const fs::path src = tmp("arcsrc"), out = tmp("arcout");
  write(src / "circle.svg", std::string(kHead) + "<circle cx='0' cy='0' r='5'/></svg>");
  write(src / "door.svg", std::string(kHead) + "<path d='M 0 0 L 10 0 A 5 5 0 0 1 0 0 Z'/></svg>");
  write(src / "square.svg", std::string(kHead) + "<rect x='1' y='1' width='2' height='3'/></svg>");
  const CmdResult r = run("gen clipart --source " + src.string() + " --out " + out.string() +
                          " --jobs 2 --quiet --arcs approximate");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("files: 3; converted and cleaned: 3 (3 polynomial, 0 with rational arcs); rejected: 0"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("arcs approximated by cubics: 6 arcs in 2 polynomial instances"), std::string::npos)
      << r.output;
  const auto m = nlohmann::json::parse(bguard::read_file((out / "manifest.json").string()));
  EXPECT_EQ(m["arcs"], "approximate");
  EXPECT_EQ(m["summary"]["polynomial"], 3u);
  EXPECT_EQ(m["summary"]["rational"], 0u);
  EXPECT_EQ(m["summary"]["approximated_instances"], 2u);
  EXPECT_EQ(m["summary"]["approximated_arcs"], 6u);
  EXPECT_EQ(m["summary"]["changes_by_kind"]["rational_approximated"], 6u);
  std::map<std::string, std::size_t> rows;
  for (const auto& e : m["files"]) {
    EXPECT_EQ(e["status"], "ok") << e.dump();
    EXPECT_EQ(e["rational_out"], 0u);
    rows[fs::path(e["source"].get<std::string>()).filename().string()] = e.value("approximated_arcs", std::size_t(0));
  }
  EXPECT_EQ(rows["circle.svg"], 4u);
  EXPECT_EQ(rows["door.svg"], 2u);
  EXPECT_EQ(rows["square.svg"], 0u);
  const auto poly = nlohmann::json::parse(bguard::read_file((out / "poly" / "manifest.json").string()));
  ASSERT_EQ(poly["instances"].size(), 3u);
  std::map<std::string, std::size_t> inst;
  for (const auto& e : poly["instances"]) {
    EXPECT_EQ(e["rational"], false);
    inst[e["file"].get<std::string>()] = e.value("approximated_arcs", std::size_t(0));
  }
  EXPECT_EQ(inst["circle.json"], 4u);
  EXPECT_EQ(inst["door.json"], 2u);
  EXPECT_EQ(inst["square.json"], 0u);
  const auto rat = nlohmann::json::parse(bguard::read_file((out / "rational" / "manifest.json").string()));
  EXPECT_TRUE(rat["instances"].empty());
  for (const char* f : {"poly/circle.json", "poly/door.json"}) {
    const auto c = nlohmann::json::parse(bguard::read_file((out / f).string()));
    for (const auto& k : c["curves"]) EXPECT_FALSE(k.contains("weights")) << f;
    expect_certified_mesh(out, f);
  }
  fs::remove_all(src);
  fs::remove_all(out);
}

TEST(GenClipartCli, UsageErrors) {
  EXPECT_EQ(run("gen clipart --source /tmp --out /tmp/x --arcs bogus").code, 2);
  EXPECT_EQ(run("gen clipart --source /tmp --out /tmp/x --arcs").code, 2);
  EXPECT_EQ(run("gen clipart --out /tmp/x").code, 2);
  EXPECT_EQ(run("gen clipart --source openclipart").code, 2);
  EXPECT_EQ(run("gen clipart --source /nonexistent/dir --out " + tmp("none").string()).code, 5);
  EXPECT_EQ(run("gen clipart-like --count 0 --out /tmp/x").code, 2);
}

TEST(GenClipartLikeCli, ManifestRecordsEveryDefectAndCleanLogsIt) {
  const fs::path out = tmp("like");
  CmdResult r = run("gen clipart-like --count 8 --seed 2 --curves 12 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = nlohmann::json::parse(bguard::read_file((out / "manifest.json").string()));
  EXPECT_EQ(m["format"], "bguard-clipart-like-manifest");
  ASSERT_EQ(m["instances"].size(), 8u);
  std::size_t checked = 0;
  for (const auto& inst : m["instances"]) {
    const fs::path in = out / inst["file"].get<std::string>();
    const CmdResult c = run("clean " + in.string() + " -o " + (out / "c.json").string() + " --log " +
                            (out / "log.json").string() + " --fill-rule " + inst["fill_rule"].get<std::string>());
    ASSERT_EQ(c.code, 0) << in << ": " << c.output;
    EXPECT_NE(c.output.find("input check (BG Sec. 3.1) after: passed"), std::string::npos) << c.output;
    const auto log = nlohmann::json::parse(bguard::read_file((out / "log.json").string()));
    ASSERT_EQ(inst["defects"].size(), 3u);
    for (const auto& d : inst["defects"]) {
      std::set<long> named;
      for (const auto& k : d["curves"]) named.insert(k.get<long>());
      named.insert(d["curve"].get<long>());
      bool found = false;
      for (const auto& e : log["changes"]) {
        const bool kind = std::find(d["expected_log_kinds"].begin(), d["expected_log_kinds"].end(), e["kind"]) !=
                          d["expected_log_kinds"].end();
        found = found || (kind && (named.count(e["curve"].get<long>()) ||
                                   (e.contains("other") && named.count(e["other"].get<long>()))));
      }
      EXPECT_TRUE(found) << inst["file"] << ": " << d.dump();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 24u);
  // Deterministic: the same command writes the same files.
  const fs::path again = tmp("like2");
  ASSERT_EQ(run("gen clipart-like --count 8 --seed 2 --curves 12 --jobs 1 --out " + again.string()).code, 0);
  EXPECT_EQ(bguard::read_file((out / "clipart-like_0005.json").string()),
            bguard::read_file((again / "clipart-like_0005.json").string()));
  fs::remove_all(out);
  fs::remove_all(again);
}
