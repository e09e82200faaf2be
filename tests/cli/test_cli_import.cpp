// `bguard import`: hostile SVG files refused in bounded time and memory with
// a clear message and no output, and imported glyphs and SVG shapes meshed on
// both backends and certified by `bguard verify`.
#include <gtest/gtest.h>

#include "tests/run_command.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using CliRun = bguard::test::CmdResult;

/// Runs bguard under a 2 GiB address-space limit and a 60 s timeout.
CliRun run(const std::string& args) {
  return bguard::test::run_command("ulimit -v 2097152; timeout 60 " + std::string(BGUARD_BINARY) + " " + args);
}

constexpr int kOk = 0, kInvalidInput = 3;
const char* kHead = "<svg xmlns='http://www.w3.org/2000/svg' xmlns:xlink='http://www.w3.org/1999/xlink'>";

class ImportCli : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("bguard_import_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
  }
  void expect_refused(const std::string& file, std::initializer_list<std::string> needles) {
    SCOPED_TRACE(file);
    const fs::path out = dir / "out.json";
    const CliRun r = run("import svg " + file + " -o " + out.string());
    EXPECT_EQ(r.code, kInvalidInput) << r.output;
    EXPECT_LT(r.seconds, 20.0) << "bounded time";
    EXPECT_NE(r.output.find(file), std::string::npos) << "names the file: " << r.output;
    for (const auto& n : needles) EXPECT_NE(r.output.find(n), std::string::npos) << "expected '" << n << "' in: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "no output on refusal";
    // bguard mesh reads SVG too, and refuses the same way.
    const CliRun m = run("mesh " + file + " -o " + out.string());
    EXPECT_EQ(m.code, kInvalidInput) << m.output;
    EXPECT_FALSE(fs::exists(out));
  }
};

TEST_F(ImportCli, TruncatedXml) {
  expect_refused(write("trunc.svg", std::string(kHead) + "<path d='M 0 0 L 1 0 L 1 1 Z'/><g>"), {"malformed XML", "line"});
}

TEST_F(ImportCli, BadPathStringNamesTheElement) {
  expect_refused(write("badpath.svg", std::string(kHead) + "\n<path id='leaf' d='M 0 0 L 1 0 Q 1'/></svg>"),
                 {"<path id=\"leaf\"> (line 2)", "expected a number"});
}

TEST_F(ImportCli, NanAndHugeCoordinates) {
  expect_refused(write("nan.svg", std::string(kHead) + "<path d='M 0 0 L nan 0 L 1 1 Z'/></svg>"), {"expected a number"});
  expect_refused(write("huge.svg", std::string(kHead) + "<path d='M 0 0 L 1e300 0 L 1 1 Z'/></svg>"),
                 {"outside the admissible range"});
  expect_refused(write("exp.svg", std::string(kHead) + "<circle r='1e99999999'/></svg>"), {"exponent beyond"});
}

TEST_F(ImportCli, RecursiveUse) {
  expect_refused(write("rec.svg", std::string(kHead) + "<g id='a'><circle r='1'/><use xlink:href='#a' x='3'/></g></svg>"),
                 {"recursive <use>"});
}

TEST_F(ImportCli, ExponentialUseExpansion) {
  // 10 uses per level, 9 levels: 10^9 instances if expanded.
  std::string s = std::string(kHead) + "<defs><path id='l0' d='M 0 0 L 1 0 L 1 1 Z'/>";
  for (int l = 1; l <= 9; ++l) {
    s += "<g id='l" + std::to_string(l) + "'>";
    for (int k = 0; k < 10; ++k) s += "<use href='#l" + std::to_string(l - 1) + "'/>";
    s += "</g>";
  }
  s += "</defs><use href='#l9'/></svg>";
  expect_refused(write("usebomb.svg", s), {"element instances", "refused"});
}

TEST_F(ImportCli, ExternalEntity) {
  expect_refused(write("xxe.svg", "<?xml version='1.0'?><!DOCTYPE svg [<!ENTITY xxe SYSTEM 'file:///etc/passwd'>]>" +
                                      std::string(kHead) + "<text>&xxe;</text></svg>"),
                 {"external entit", "refused"});
}

TEST_F(ImportCli, NetworkReferences) {
  expect_refused(write("net.svg", "<!DOCTYPE svg [<!ENTITY net SYSTEM 'http://127.0.0.1:9/x.xml'>]>" + std::string(kHead) +
                                      "<g>&net;</g></svg>"),
                 {"external entit", "never fetched"});
  expect_refused(write("pe.svg", "<!DOCTYPE svg [<!ENTITY % p SYSTEM 'http://127.0.0.1:9/p.dtd'> %p;]>" + std::string(kHead) +
                                     "</svg>"),
                 {"external", "refused"});
  // The usual DOCTYPE naming the SVG 1.1 DTD on the network is read without fetching it.
  const std::string ok = write("doctype.svg",
                               "<?xml version='1.0'?><!DOCTYPE svg PUBLIC '-//W3C//DTD SVG 1.1//EN' "
                               "'http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd'>" +
                                   std::string(kHead) + "<rect width='2' height='1'/></svg>");
  const CliRun r = run("import svg " + ok + " -o " + (dir / "ok.json").string());
  EXPECT_EQ(r.code, kOk) << r.output;
  EXPECT_LT(r.seconds, 20.0);
}

TEST_F(ImportCli, BillionLaughs) {
  std::string s = "<?xml version='1.0'?><!DOCTYPE svg [<!ENTITY lol 'lol'>";
  s += "<!ENTITY lol1 '&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;'>";
  for (int l = 2; l <= 9; ++l) {
    s += "<!ENTITY lol" + std::to_string(l) + " '";
    for (int k = 0; k < 10; ++k) s += "&lol" + std::to_string(l - 1) + ";";
    s += "'>";
  }
  s += "]>" + std::string(kHead) + "<desc>&lol9;</desc><path d='M 0 0 L 1 0 L 1 1 Z' id='&lol9;'/></svg>";
  expect_refused(write("lol.svg", s), {"entit"});
}

TEST_F(ImportCli, HundredMegabyteFile) {
  const fs::path big = dir / "big.svg";
  {
    std::ofstream f(big);
    f << kHead;
  }
  fs::resize_file(big, 100u << 20);  // sparse: refused by its size, unread
  expect_refused(big.string(), {"bytes, above the SVG import limit"});
}

TEST_F(ImportCli, DeepNesting) {
  std::string s = kHead;
  for (int i = 0; i < 100000; ++i) s += "<g>";
  expect_refused(write("deep.svg", s), {"malformed XML"});
}

TEST_F(ImportCli, StrictAndLog) {
  const std::string in = write("stroke.svg", std::string(kHead) + "<circle r='2' stroke='black'/></svg>");
  const fs::path out = dir / "c.json", log = dir / "c.log.json";
  CliRun r = run("import svg " + in + " -o " + out.string() + " --strict");
  EXPECT_EQ(r.code, kInvalidInput) << r.output;
  EXPECT_NE(r.output.find("stroke not imported"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run("import svg " + in + " -o " + out.string() + " --log " + log.string());
  EXPECT_EQ(r.code, kOk) << r.output;
  EXPECT_NE(r.output.find("4 curves (4 rational), domain closed; loops: 1 boundary"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("input check (BG Sec. 3.1): passed"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out));
  std::ifstream lf(log);
  const std::string text((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"bguard-import-log\""), std::string::npos);
  EXPECT_NE(text.find("\"role\": \"boundary\""), std::string::npos) << text;
}

/// Imports, meshes with `construction` on both backends and verifies
/// (exact conformance for the exact backend, rounded for the float one).
void mesh_and_certify(const fs::path& dir, const std::string& curves, const std::string& construction) {
  for (const char* backend : {"exact", "float"}) {
    SCOPED_TRACE(curves + " / " + backend + " / " + construction);
    const std::string mesh = (dir / (std::string(backend) + ".mesh.json")).string();
    const CliRun m = run("mesh " + curves + " -o " + mesh + " --backend " + backend + " --construction " + construction);
    ASSERT_EQ(m.code, kOk) << m.output;
    const CliRun v = run("verify " + mesh + " --curves " + curves +
                         (std::string(backend) == "float" ? " --conformance rounded" : ""));
    EXPECT_EQ(v.code, kOk) << v.output;
    EXPECT_NE(v.output.find("CERTIFIED"), std::string::npos) << v.output;
  }
}

bool have(const char* path) {
  if (fs::exists(path)) return true;
  std::fprintf(stderr, "skipping: %s not installed (scripts/setup.sh installs it)\n", path);
  return false;
}

TEST_F(ImportCli, TrueTypeGlyphMeshesAndIsCertified) {
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (!have(font)) GTEST_SKIP();
  const std::string curves = (dir / "glyph.json").string();
  const CliRun r = run(std::string("import font ") + font + " --glyph U+0061 -o " + curves);
  ASSERT_EQ(r.code, kOk) << r.output;
  EXPECT_NE(r.output.find("loops: 2 boundary, 0 interface"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("input check (BG Sec. 3.1): passed"), std::string::npos) << r.output;
  mesh_and_certify(dir, curves, "bg");
}

TEST_F(ImportCli, CffGlyphMeshesAndIsCertified) {
  const char* font = "/usr/share/fonts/opentype/urw-base35/NimbusSans-Regular.otf";
  if (!have(font)) GTEST_SKIP();
  const std::string curves = (dir / "glyph.json").string();
  const CliRun r = run(std::string("import font ") + font + " --glyph o -o " + curves);
  ASSERT_EQ(r.code, kOk) << r.output;
  EXPECT_NE(r.output.find("input check (BG Sec. 3.1): passed"), std::string::npos) << r.output;
  mesh_and_certify(dir, curves, "bg");
}

TEST_F(ImportCli, SvgArcsMeshWithRbgAndAreCertified) {
  // A ring (evenodd) drawn with arcs: rational quadratics, meshed by RBG.
  const std::string svg = write("ring.svg", std::string(kHead) +
                                                "<path fill-rule='evenodd' d='M 4 0 A 4 4 0 0 1 -4 0 A 4 4 0 0 1 4 0 Z "
                                                "M 2 0 A 2 2 0 1 0 -2 0 A 2 2 0 1 0 2 0 Z'/></svg>");
  const std::string curves = (dir / "ring.json").string();
  const CliRun r = run("import svg " + svg + " -o " + curves);
  ASSERT_EQ(r.code, kOk) << r.output;
  EXPECT_NE(r.output.find("8 curves (8 rational), domain closed; loops: 2 boundary"), std::string::npos) << r.output;
  mesh_and_certify(dir, curves, "rbg");
  // The SVG file itself is accepted where curves are read.
  const std::string mesh = (dir / "direct.mesh.json").string();
  const CliRun m = run("mesh " + svg + " -o " + mesh + " --backend exact");
  ASSERT_EQ(m.code, kOk) << m.output;
  const CliRun v = run("verify " + mesh + " --curves " + svg);
  EXPECT_EQ(v.code, kOk) << v.output;
}

}  // namespace
