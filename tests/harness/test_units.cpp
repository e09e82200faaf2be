// Units of the harness: shard spec and assignment, memory sizes, row files
// (torn last line, v1 rows), dataset folders with and without manifest,
// variants and keys, curved-element shape figures.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "harness/driver.hpp"
#include "harness/instances.hpp"
#include "harness/results.hpp"
#include "harness/tasks.hpp"
#include "harness/worker.hpp"

namespace bguard::harness {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("bguard_hu_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::remove_all(path); fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(Shard, ParsesOnlyValidSpecs) {
  ASSERT_TRUE(parse_shard("1/1"));
  EXPECT_EQ(parse_shard("2/3")->k, 2);
  EXPECT_EQ(parse_shard("2/3")->n, 3);
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "a/b", "1/3x", "-1/3", "1//3"}) EXPECT_FALSE(parse_shard(bad)) << bad;
}

TEST(Shard, EveryKeyInExactlyOneShardAndStableAcrossRuns) {
  // FNV-1a 64 reference value: the assignment must not depend on the machine.
  EXPECT_EQ(key_hash(""), 14695981039346656037ull);
  EXPECT_EQ(key_hash("a"), 0xaf63dc4c8601ec8cull);
  std::size_t counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const std::string key = "A/inst" + std::to_string(i) + "|exact|1e-2";
    int owners = 0;
    for (int k = 1; k <= 3; ++k)
      if (in_shard(key, Shard{k, 3})) { ++owners; ++counts[k - 1]; }
    EXPECT_EQ(owners, 1) << key;
  }
  for (auto c : counts) EXPECT_GT(c, 800u) << "shards roughly balanced";
}

TEST(Memory, Sizes) {
  EXPECT_EQ(*parse_memory("4G"), 4ull << 30);
  EXPECT_EQ(*parse_memory("512M"), 512ull << 20);
  EXPECT_EQ(*parse_memory("512MB"), 512ull << 20);
  EXPECT_EQ(*parse_memory("100"), 100ull << 20);
  EXPECT_EQ(*parse_memory("0"), 0u);
  EXPECT_FALSE(parse_memory("lots"));
  EXPECT_FALSE(parse_memory("-1G"));
  EXPECT_FALSE(parse_memory("4T"));
}

TEST(Rows, TornLastLineIsCutAndSkipped) {
  TempDir d;
  const auto runs = (d.path / kRunsFile).string();
  std::ofstream(runs) << "{\"key\":\"a\"}\n{\"key\":\"b\"}\n{\"key\":\"c\",\"outc";  // killed mid-write
  std::size_t skipped = 0;
  EXPECT_EQ(read_rows(runs, &skipped).size(), 2u);
  EXPECT_EQ(skipped, 1u);
  {
    RowWriter w(d.path.string());
    w.append("{\"key\":\"c\"}");
  }
  const auto rows = read_rows(runs, &skipped);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(skipped, 0u);
  EXPECT_EQ(row_keys(rows), (std::set<std::string>{"a", "b", "c"}));
}

TEST(Datasets, FolderWithoutManifestListsJsonFilesSorted) {
  TempDir d;
  const fs::path ds = d.path / "setX";
  fs::create_directories(ds);
  for (const char* f : {"b.json", "a.json", "notes.txt"}) std::ofstream(ds / f) << "[]";
  const auto inst = list_dataset(ds.string());
  ASSERT_EQ(inst.size(), 2u);
  EXPECT_EQ(inst[0].name, "a");
  EXPECT_EQ(inst[1].name, "b");
  EXPECT_EQ(inst[0].dataset, "setX");
  EXPECT_TRUE(fs::path(inst[0].file).is_absolute());
}

TEST(Datasets, ManifestNamesTheSetAndItsInstances) {
  TempDir d;
  const fs::path ds = d.path / "folder";
  fs::create_directories(ds);
  for (const char* f : {"i0.json", "i1.json", "stray.json"}) std::ofstream(ds / f) << "[]";
  std::ofstream(ds / "manifest.json")
      << R"({"dataset": "A", "seed": 1, "instances": [{"file": "i1.json", "curves": 50}, {"file": "i0.json"}]})";
  const auto inst = list_dataset(ds.string());
  ASSERT_EQ(inst.size(), 2u);
  EXPECT_EQ(inst[0].dataset, "A");
  EXPECT_EQ(inst[0].name, "i0");
  std::ofstream(ds / "manifest.json") << R"({"dataset": "A", "instances": ["missing.json"]})";
  EXPECT_THROW(list_dataset(ds.string()), IoError);
  EXPECT_THROW(list_dataset((d.path / "nope").string()), IoError);
}

TEST(Tasks, KeysOrderAndSavedMeshes) {
  std::vector<std::vector<Instance>> sets{{{"A", "i0", "/x/i0.json"}, {"A", "i1", "/x/i1.json"}}};
  const auto v = make_variants({ConstructionId::automatic}, {"exact", "float"}, {OPoint::midpoint}, {"1e-1", "1e-2"});
  const auto t = make_tasks(sets, v, 1);
  ASSERT_EQ(t.size(), 8u);
  EXPECT_EQ(t[0].key(), "A/i0|auto/exact|1e-1");
  EXPECT_EQ(t[3].key(), "A/i0|auto/float|1e-2");
  EXPECT_EQ(t[4].key(), "A/i1|auto/exact|1e-1");
  EXPECT_TRUE(t[3].save_mesh);
  EXPECT_FALSE(t[4].save_mesh);
  sets.push_back(sets[0]);
  EXPECT_THROW(make_tasks(sets, v, 0), IoError);
}

TEST(Tasks, VariantsAreTheCrossProductAndBgTakesTheMidpointOnly) {
  const auto v = make_variants({ConstructionId::bg, ConstructionId::rbg, ConstructionId::rbg_visibility},
                               {"exact", "float"}, {OPoint::midpoint, OPoint::p0}, {"1e-2"});
  std::vector<std::string> names;
  for (const auto& x : v) names.push_back(x.name() + "|" + x.mu);
  EXPECT_EQ(names, (std::vector<std::string>{"bg/exact|1e-2", "bg/float|1e-2", "rbg/exact|1e-2", "rbg/exact+o=p0|1e-2",
                                             "rbg/float|1e-2", "rbg/float+o=p0|1e-2", "rbg-visibility/exact|1e-2",
                                             "rbg-visibility/exact+o=p0|1e-2", "rbg-visibility/float|1e-2",
                                             "rbg-visibility/float+o=p0|1e-2"}));
  // bg alone with a non-default o only: still one bg run per backend and mu.
  const auto only_p0 = make_variants({ConstructionId::bg}, {"exact"}, {OPoint::p0}, {"1e-1", "1e-2"});
  ASSERT_EQ(only_p0.size(), 2u);
  EXPECT_EQ(only_p0[0].name(), "bg/exact");
  EXPECT_EQ(only_p0[1].mu, "1e-2");
}

// The step (3) option is part of the variant: its own key, row field and
// mesh file name, so refined and plain runs can share a results directory.
TEST(Tasks, Step3OptionIsPartOfTheKeyAndTheRow) {
  const std::vector<std::vector<Instance>> sets{{{"A", "i0", "/x/i0.json"}}};
  const Step3Option cdt = *parse_step3("cdt:25,1/2");
  const auto plain = make_tasks(sets, make_variants({ConstructionId::bg}, {"float"}, {OPoint::midpoint}, {"1e-2"}), 1);
  const auto refined =
      make_tasks(sets, make_variants({ConstructionId::bg}, {"float"}, {OPoint::midpoint}, {"1e-2"}, cdt), 1);
  ASSERT_EQ(refined.size(), 1u);
  EXPECT_EQ(plain[0].key(), "A/i0|bg/float|1e-2");
  EXPECT_EQ(refined[0].key(), "A/i0|bg/float+step3=cdt:25,1/2|1e-2");
  EXPECT_EQ(mesh_file_name(refined[0]), "i0.bg.float.step3-cdt:25,1.2.mu1e-2.mesh.json");  // no '/' in a file name
  const auto r = failure_row("A", "i0", "/x/i0.json", refined[0].variant, "crash", "x");
  EXPECT_EQ(r["step3"], "cdt:25,1/2");
  EXPECT_EQ(r["variant"], "bg/float+step3=cdt:25,1/2");
  EXPECT_EQ(failure_row("A", "i0", "/x/i0.json", plain[0].variant, "crash", "x")["step3"], "plain");
}

TEST(Tasks, TwoConstructionsOnOneInstanceHaveDistinctKeysAndMeshFiles) {
  const std::vector<std::vector<Instance>> sets{{{"A", "i0", "/x/i0.json"}}};
  const auto t = make_tasks(
      sets, make_variants({ConstructionId::rbg, ConstructionId::rbg_conepair}, {"float"}, {OPoint::p0}, {"1e-2"}), 1);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].key(), "A/i0|rbg/float+o=p0|1e-2");
  EXPECT_EQ(t[1].key(), "A/i0|rbg-conepair/float+o=p0|1e-2");
  EXPECT_EQ(mesh_file_name(t[0]), "i0.rbg.float.o-p0.mu1e-2.mesh.json");
  EXPECT_EQ(mesh_file_name(t[1]), "i0.rbg-conepair.float.o-p0.mu1e-2.mesh.json");
  const Task plain{{"A", "i0", "/x/i0.json"}, Variant{ConstructionId::rbg_visibility, "exact", "1e-3", OPoint::midpoint, {}}};
  EXPECT_EQ(mesh_file_name(plain), "i0.rbg-visibility.exact.mu1e-3.mesh.json");
}

TEST(Rows, FailureRowCarriesTheVariant) {
  const auto r = failure_row("A", "i0", "/x/i0.json", Variant{ConstructionId::rbg, "float", "1e-2", OPoint::p0, {}}, "crash",
                             "boom");
  EXPECT_EQ(r["format"], "bguard-run");
  EXPECT_EQ(r["version"], 2);
  EXPECT_EQ(r["key"], "A/i0|rbg/float+o=p0|1e-2");
  EXPECT_EQ(r["variant"], "rbg/float+o=p0");
  EXPECT_EQ(r["construction"], "rbg");
  EXPECT_TRUE(r["construction_used"].is_null());
  EXPECT_EQ(r["backend"], "float");
  EXPECT_EQ(r["o_point"], "p0");
  EXPECT_EQ(r["mu"], "1e-2");
  EXPECT_EQ(r["failure"]["kind"], "crash");
}

TEST(Rows, VersionOneRowsAreReadAsBg) {
  TempDir d;
  const auto runs = (d.path / kRunsFile).string();
  std::ofstream(runs) << R"({"format":"bguard-run","version":1,"key":"A/i0|float|1e-2","dataset":"A","instance":"i0","backend":"float","mu":"1e-2","outcome":"success"})"
                      << "\n"
                      << R"({"format":"bguard-run","version":2,"key":"A/i0|rbg/exact|1e-2","dataset":"A","instance":"i0","variant":"rbg/exact","construction":"rbg","construction_used":"rbg","backend":"exact","o_point":"midpoint","mu":"1e-2"})"
                      << "\n";
  const auto rows = read_rows(runs);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["key"], "A/i0|bg/float|1e-2");
  EXPECT_EQ(rows[0]["variant"], "bg/float");
  EXPECT_EQ(rows[0]["construction"], "bg");
  EXPECT_EQ(rows[0]["construction_used"], "bg");
  EXPECT_EQ(rows[0]["o_point"], "midpoint");
  EXPECT_EQ(rows[1]["key"], "A/i0|rbg/exact|1e-2");  // v2 rows as they are
  EXPECT_EQ(row_keys(rows), (std::set<std::string>{"A/i0|bg/float|1e-2", "A/i0|rbg/exact|1e-2"}));
}

TEST(Shape, HeightOverWidthOfCurvedElementsFromTheirCurveEdge) {
  Mesh<Rational> m;
  m.vertices = {{Rational(0), Rational(0)}, {Rational(2), Rational(0)}, {Rational(1), Rational(1)},
                {Rational(0), Rational(1)}, {Rational(5), Rational(5)}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 4, 2}};
  m.curved = {1, 1, 0};
  // Triangle 1's curve edge is edge 2 (c->a: (0,1)->(0,0), length 1); its tip (2,0) is 2 away.
  m.curve_edges = {CurveEdge{1, 2, 0, Rational(0), Rational(1)}};
  const auto hw = curved_height_over_width(m);
  ASSERT_EQ(hw.size(), 2u);
  EXPECT_DOUBLE_EQ(hw[0], 0.5);  // no curve edge listed: edge 0, base (0,0)-(2,0), tip (1,1)
  EXPECT_DOUBLE_EQ(hw[1], 2.0);
  const auto s = height_over_width_summary(hw);
  EXPECT_DOUBLE_EQ(s["max"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["mean"].get<double>(), 1.25);
  EXPECT_EQ(s["count"], 2);
  const auto none = height_over_width_summary({});
  EXPECT_TRUE(none["max"].is_null() && none["mean"].is_null());
  EXPECT_EQ(none["count"], 0);
}

}  // namespace
}  // namespace bguard::harness
