// Every generated instance of every dataset (CI-sized samples) passes the exact
// input-assumption check (BG Sec. 3.1), and shows the dataset's character.
#include <gtest/gtest.h>

#include <map>

#include "core/curve_io.hpp"
#include "core/input_checks.hpp"
#include "datasets_gen/datasets.hpp"

using namespace bguard;
using namespace bguard::gen;

namespace {
struct Shape {
  std::size_t curves = 0, corners = 0, smooth = 0, valence4 = 0, dangling = 0;
  bool rational = false;
  double wmin = 1e300, wmax = 0;
};
Vec2<Rational> out_dir(const InputCurve& c, int end) {
  const auto& p = c.poles;
  return end == 0 ? Vec2<Rational>(p[1] - p[0]) : Vec2<Rational>(p[p.size() - 2] - p.back());
}
Shape shape_of(const CurveSet& s) {
  Shape r;
  r.curves = s.curves.size();
  std::map<std::pair<Rational, Rational>, std::vector<std::pair<std::size_t, int>>> v;
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const auto& c = s.curves[i];
    v[{c.poles.front().x, c.poles.front().y}].push_back({i, 0});
    v[{c.poles.back().x, c.poles.back().y}].push_back({i, 1});
    if (!c.is_polynomial()) {
      r.rational = true;
      for (std::size_t k = 1; k + 1 < c.weights.size(); ++k) {
        r.wmin = std::min(r.wmin, c.weights[k].get_d());
        r.wmax = std::max(r.wmax, c.weights[k].get_d());
      }
    }
  }
  for (const auto& [pt, ends] : v) {
    if (ends.size() == 1) ++r.dangling;
    if (ends.size() == 4) ++r.valence4;
    if (ends.size() == 2) {
      const auto a = out_dir(s.curves[ends[0].first], ends[0].second);
      const auto b = out_dir(s.curves[ends[1].first], ends[1].second);
      const bool smooth = cross(a, b) == 0 && dot(a, b) < 0;
      (smooth ? r.smooth : r.corners)++;
    }
  }
  return r;
}
Shape gen_checked(const std::string& ds, std::size_t index, bool rational = false, int degree = 0, std::size_t curves = 0) {
  GenParams p;
  p.dataset = ds;
  p.count = index + 1;
  p.seed = 2026;
  p.rational = rational;
  p.degree = degree;
  p.curves = curves;
  EXPECT_EQ(validate(p), "");
  const Instance in = generate_instance(p, index);
  // Independent re-check through the file format (what the mesher reads).
  const CurveSet back = parse_curves(curves_to_json(in.set), in.name);
  const InputCheckResult r = check_input_assumptions(back);
  EXPECT_TRUE(r.ok()) << in.name << ": " << (r.ok() ? "" : r.violations.front().message);
  return shape_of(back);
}
}  // namespace

TEST(Proofs, A_ClosedC0LoopWithCorners) {
  for (std::size_t i = 0; i < 5; ++i) {
    const Shape s = gen_checked("A", i);
    EXPECT_EQ(s.curves, 50u);
    EXPECT_EQ(s.dangling, 0u);
    EXPECT_GT(s.corners, 0u);
  }
}
TEST(Proofs, B_ClosedC1LoopWithoutCorners) {
  for (std::size_t i = 0; i < 5; ++i) {
    const Shape s = gen_checked("B", i);
    EXPECT_EQ(s.curves, 50u);
    EXPECT_EQ(s.corners, 0u);
    EXPECT_EQ(s.smooth, 50u);
  }
}
TEST(Proofs, C_IsolatedCurves) {
  for (std::size_t i = 0; i < 3; ++i) {
    const Shape s = gen_checked("C", i);
    EXPECT_EQ(s.curves, 100u);
    EXPECT_EQ(s.dangling, 200u);
  }
}
TEST(Proofs, D_NetworkWithValence4BranchPoints) {
  std::size_t v4 = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    const Shape s = gen_checked("D", i);
    EXPECT_GE(s.curves, 90u);
    EXPECT_LE(s.curves, 110u);
    v4 += s.valence4;
  }
  EXPECT_GT(v4, 10u);
}
TEST(Proofs, RationalVariantsHaveWeightsInRange) {
  for (const char* ds : {"A", "B", "C", "D"}) {
    const Shape s = gen_checked(ds, 0, true);
    EXPECT_TRUE(s.rational) << ds;
    if (std::string(ds) != "D") {  // D's pieces carry reparametrised weights
      EXPECT_GT(s.wmin, 0.1) << ds;
      EXPECT_LT(s.wmax, 10.0) << ds;
    }
  }
  EXPECT_EQ(gen_checked("B", 1, true).corners, 0u);  // C1 kept with equal weights at joints
}
TEST(Proofs, OtherDegrees) {
  for (int n : {1, 2, 4, 5}) {
    gen_checked("A", 0, false, n);
    if (n >= 2) EXPECT_EQ(gen_checked("B", 0, false, n).corners, 0u) << n;
    gen_checked("C", 0, false, n, 30);
    gen_checked("D", 0, false, n, 40);
  }
}
TEST(Proofs, Sweeps) {
  for (auto [ds, n] : {std::pair<const char*, std::size_t>{"sweep-10", 10}, {"sweep-100", 100}, {"sweep-1000", 1000}}) {
    const Shape s = gen_checked(ds, 0);
    EXPECT_GE(s.curves, n - n / 10);
    EXPECT_LE(s.curves, n + n / 10);
  }
}
TEST(Proofs, NamedFigures) {
  std::map<std::string, std::size_t> expect_curves = {
      {"bg-fig15", 1},      {"bg-fig16", 411},       {"bg-fig17", 11},      {"bg-fig19", 2},   {"rbg-fig8", 8},
      {"rbg-fig9-spiral", 13}, {"rbg-fig9-gear", 532}, {"rbg-fig10", 7}};
  for (const auto& d : all_datasets()) {
    if (d.kind != DatasetKind::named || !group_members(d.name).empty()) continue;
    GenParams p;
    p.dataset = d.name;
    ASSERT_EQ(validate(p), "");
    for (std::size_t i = 0; i < instance_count(p); ++i) {
      const Instance in = generate_instance(p, i);  // proves, throws on failure
      EXPECT_TRUE(check_input_assumptions(parse_curves(curves_to_json(in.set), in.name)).ok()) << in.name;
      if (expect_curves.count(d.name)) EXPECT_EQ(in.set.curves.size(), expect_curves[d.name]) << d.name;
    }
  }
  GenParams f7;
  f7.dataset = "rbg-fig7";
  ASSERT_EQ(validate(f7), "");
  EXPECT_EQ(instance_count(f7), 5u);
  GenParams f3;
  f3.dataset = "bg-fig3";
  ASSERT_EQ(validate(f3), "");
  EXPECT_EQ(instance_count(f3), 2u);
}
