// Units of the harness: shard spec and assignment, memory sizes, row files
// (torn last line), dataset folders with and without manifest.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "harness/driver.hpp"
#include "harness/instances.hpp"
#include "harness/results.hpp"
#include "harness/tasks.hpp"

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
  const auto t = make_tasks(sets, {"exact", "float"}, {"1e-1", "1e-2"}, 1);
  ASSERT_EQ(t.size(), 8u);
  EXPECT_EQ(t[0].key(), "A/i0|exact|1e-1");
  EXPECT_EQ(t[3].key(), "A/i0|float|1e-2");
  EXPECT_TRUE(t[3].save_mesh);
  EXPECT_FALSE(t[4].save_mesh);
  sets.push_back(sets[0]);
  EXPECT_THROW(make_tasks(sets, {"exact"}, {"1e-2"}, 0), IoError);
}

}  // namespace
}  // namespace bguard::harness
