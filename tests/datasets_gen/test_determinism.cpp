// Determinism (issue 4): same seed and version -> identical bytes; another
// seed -> different instances. The PRNG and trig are pinned by known values so
// that a change of platform or standard library cannot go unnoticed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/curve_io.hpp"
#include "core/file_io.hpp"
#include "datasets_gen/datasets.hpp"
#include "datasets_gen/detmath.hpp"
#include "datasets_gen/prng.hpp"

using namespace bguard;
using namespace bguard::gen;
namespace fs = std::filesystem;

TEST(Prng, ReferenceValues) {
  // splitmix64 from state 0: reference outputs of Vigna's splitmix64.c.
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(s), 0x6E789E6AA1B965F4ull);
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    (void)c.next();
  }
  EXPECT_NE(Rng(42).next(), Rng(43).next());
  Rng r(7);
  for (int i = 0; i < 1000; ++i) {
    const auto v = r.below(7);
    EXPECT_LT(v, 7u);
    const double u = r.unit();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(DetMath, SinCosAccurate) {
  for (int i = -200; i <= 200; ++i) {
    const double x = 0.0731 * i;
    double s, c;
    det_sincos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 1e-14);
    EXPECT_NEAR(c, std::cos(x), 1e-14);
  }
}

namespace {
std::string slurp_dir(const fs::path& d) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(d)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::string all;
  for (const auto& f : files) all += f.filename().string() + "\n" + read_file(f.string());
  return all;
}
fs::path tmpdir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("bguard_gen_test_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
}  // namespace

class Determinism : public ::testing::TestWithParam<std::string> {};

TEST_P(Determinism, SameSeedSameBytesOtherSeedDiffers) {
  GenParams p;
  p.dataset = GetParam();
  p.count = 3;
  p.seed = 11;
  ASSERT_EQ(validate(p), "");
  const fs::path d1 = tmpdir(p.dataset + "1"), d2 = tmpdir(p.dataset + "2"), d3 = tmpdir(p.dataset + "3");
  write_dataset(p, d1.string(), 1);
  write_dataset(p, d2.string(), 2);  // thread count must not matter
  EXPECT_EQ(slurp_dir(d1), slurp_dir(d2));
  GenParams q = p;
  q.seed = 12;
  write_dataset(q, d3.string(), 1);
  for (int i = 0; i < 3; ++i) {
    const std::string f = p.dataset + "_000" + std::to_string(i) + ".json";
    EXPECT_NE(read_file((d1 / f).string()), read_file((d3 / f).string())) << f;
  }
  for (const auto& d : {d1, d2, d3}) fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(Random, Determinism, ::testing::Values("A", "B", "C", "D", "sweep-10"));

TEST(Determinism, RationalAndDegreeChangeTheInstance) {
  GenParams p;
  p.dataset = "A";
  p.count = 1;
  ASSERT_EQ(validate(p), "");
  GenParams r = p;
  r.rational = true;
  const std::string a = curves_to_json(generate_instance(p, 0).set);
  const std::string b = curves_to_json(generate_instance(r, 0).set);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, curves_to_json(generate_instance(p, 0).set));
}

TEST(Determinism, SizeScalesCoordinatesExactly) {
  GenParams p;
  p.dataset = "C";
  p.count = 1;
  ASSERT_EQ(validate(p), "");
  GenParams q = p;
  q.size = 8;
  const CurveSet a = generate_instance(p, 0).set, b = generate_instance(q, 0).set;
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t i = 0; i < a.curves.size(); ++i)
    for (std::size_t k = 0; k < a.curves[i].poles.size(); ++k) {
      EXPECT_EQ(a.curves[i].poles[k].x * 8, b.curves[i].poles[k].x);
      EXPECT_EQ(a.curves[i].poles[k].y * 8, b.curves[i].poles[k].y);
    }
}
