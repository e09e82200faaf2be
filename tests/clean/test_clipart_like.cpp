// bguard gen clipart-like (datasets_gen/clipart.hpp) against the clean-up
// (clean/): for each injected defect kind the clean-up's log has that kind
// for that curve, the output passes the exact BG Sec. 3.1 check, the
// repaired geometry has the exact expected values (split points, valences,
// filled regions under the fill rule), a clean output cleans to itself, and
// the cleaned instances mesh on every construction x backend and are
// certified by the verifier (exact backend: always; float: when it meshes).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "backends/pipeline.hpp"
#include "clean/clean.hpp"
#include "clean/curve_ops.hpp"
#include "core/curve_io.hpp"
#include "core/input_checks.hpp"
#include "core/loop_area.hpp"
#include "datasets_gen/clipart.hpp"
#include "tests/backends/backend_types.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::gen;
using Q = Rational;
using P2 = Vec2<Q>;

namespace {

constexpr std::size_t kCurves = 12;  // small ABCD members: CI-sized

clean::CleanResult clean_instance(const MessyInstance& m) {
  return clean::clean_curves(m.set, clean::find_input_loops(m.set), {m.rule});
}

/// Log entries of `kind` naming input curve c (as the curve or the other of a pair).
std::vector<const clean::Change*> entries(const clean::CleanResult& r, const std::vector<std::string>& kinds,
                                          const std::set<long>& curves) {
  std::vector<const clean::Change*> out;
  for (const auto& c : r.log)
    if (std::find(kinds.begin(), kinds.end(), c.kind) != kinds.end() && (curves.count(c.curve) || curves.count(c.other)))
      out.push_back(&c);
  return out;
}

std::size_t ends_at(const CurveSet& s, const P2& p) {
  std::size_t k = 0;
  for (const auto& c : s.curves) k += (c.poles.front() == p) + (c.poles.back() == p);
  return k;
}

/// Membership of q in the region bounded by the curves (any order and
/// direction, closed cycles): the parity of crossings of the ray from q to
/// +x. Per curve: the winding number of the curve closed by its chord
/// (loop_area's exact winding number) plus the chord's own crossing, mod 2.
std::optional<bool> inside_by_parity(const P2& q, const CurveSet& s) {
  int parity = 0;
  for (const auto& c : s.curves) {
    const auto w = winding_number(q, {clean::restricted(c)});
    if (!w) return std::nullopt;
    const P2 a = c.poles.front(), b = c.poles.back();
    // The same half-open rule as winding_number: an edge counts when it
    // crosses the line y = q.y to the right of q.
    if ((a.y <= q.y) != (b.y <= q.y)) {
      const int o = sgn(Q((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)));
      if ((b.y > a.y && o > 0) || (b.y < a.y && o < 0)) parity ^= 1;
    }
    parity ^= (*w & 1);
  }
  return parity != 0;
}

std::vector<HomogeneousCurve> chain(const CurveSet& s, const std::vector<std::size_t>& idx) {
  std::vector<HomogeneousCurve> out;
  for (std::size_t i : idx) out.push_back(clean::restricted(s.curves[i]));
  return out;
}

/// Checks what the clean-up did about defect d of m (exact expectations per kind).
void expect_repaired(const MessyInstance& m, const Defect& d, const clean::CleanResult& r) {
  SCOPED_TRACE(m.name + " (" + m.base + "): " + to_string(d.kind) + " at curve " + std::to_string(d.curve) + ": " +
               d.parameters);
  std::set<long> named(d.curves.begin(), d.curves.end());
  named.insert(long(d.curve));
  const auto found = entries(r, expected_log_kinds(d.kind), named);
  ASSERT_FALSE(found.empty()) << "the clean-up log has no " << expected_log_kinds(d.kind).front() << " for curve "
                              << d.curve;
  const CurveSet& out = r.set;
  switch (d.kind) {
    case DefectKind::point_curve:
      EXPECT_EQ(found.front()->curve, long(d.curve));
      EXPECT_TRUE(found.front()->rejected || found.front()->kind == "point_curve_dropped");
      for (const auto& c : out.curves)
        EXPECT_FALSE(std::all_of(c.poles.begin(), c.poles.end(), [&](const P2& p) { return p == c.poles[0]; }));
      if (m.defects.size() == 1) EXPECT_EQ(out.curves.size() + 1, m.set.curves.size());
      break;
    case DefectKind::irregular_start:
    case DefectKind::irregular_end: {
      EXPECT_EQ(found.front()->curve, long(d.curve));
      // A chord's displacement is bounded by the tolerance (2^-20 of the size).
      if (found.front()->displacement) EXPECT_LE(*found.front()->displacement, 1.0 / (1 << 20) * 2.0);
      for (const auto& c : out.curves) {
        EXPECT_NE(c.poles[0], c.poles[1]);
        EXPECT_NE(c.poles[c.poles.size() - 2], c.poles.back());
      }
      break;
    }
    case DefectKind::duplicate:
    case DefectKind::reversed_duplicate:
      EXPECT_EQ(found.front()->curve, long(d.curve));
      EXPECT_EQ(found.front()->other, d.target);
      // The only defect of the instance: the output is the proven base, the copy gone.
      if (m.defects.size() == 1) EXPECT_EQ(out.curves.size() + 1, m.set.curves.size());
      break;
    case DefectKind::collinear_overlap: {
      // The chord is cut at the appended line's ends, both kept once.
      const InputCurve& L = m.set.curves[d.curve];
      EXPECT_GE(ends_at(out, L.poles[0]), 2u);
      EXPECT_GE(ends_at(out, L.poles[1]), 2u);
      break;
    }
    case DefectKind::crossing_exact: {
      ASSERT_EQ(found.front()->kind, "split_exact");
      // Both split exactly at c(1/2): a valence-4 vertex there.
      const InputCurve& L = m.set.curves[d.curve];
      const P2 mid = Q(1, 2) * (L.poles[0] + L.poles[1]);
      EXPECT_EQ(ends_at(out, mid), 4u);
      break;
    }
    case DefectKind::crossing_irrational: {
      // Split where they cross: four curve ends meet at one point off the line's ends.
      std::map<P2, std::size_t> ends;
      for (const auto& c : out.curves) {
        ++ends[c.poles.front()];
        ++ends[c.poles.back()];
      }
      std::size_t four = 0;
      for (const auto& [p, k] : ends) four += k == 4;
      EXPECT_GE(four, 1u);
      break;
    }
    case DefectKind::zero_angle:
      EXPECT_TRUE(found.front()->curve == d.target || found.front()->curve == long(d.curve));
      break;
    case DefectKind::overlap_nonzero:
    case DefectKind::overlap_evenodd: {
      // The oracle: membership of test points in the filled region of the
      // input (loop + square, windings exact, the fill rule) equals their
      // membership in the region the output bounds.
      ASSERT_EQ(d.curves.size(), 4u);
      const P2 c0 = m.set.curves[d.curves[0]].poles[0], c2 = m.set.curves[d.curves[2]].poles[0];
      const P2 ctr = Q(1, 2) * (c0 + c2), half = Q(1, 2) * (c2 - c0);
      std::vector<std::size_t> loop_idx, sq_idx(d.curves.begin(), d.curves.end());
      for (std::size_t i = 0; i < d.curves.front(); ++i) loop_idx.push_back(i);
      const auto loop = chain(m.set, loop_idx), square = chain(m.set, sq_idx);
      int tested = 0;
      for (int sx = -3; sx <= 3; sx += 2)
        for (int sy = -3; sy <= 3; sy += 2) {
          const P2 q = ctr + P2{Q(sx, 4) * half.x, Q(sy, 4) * half.y};
          const auto wl = winding_number(q, loop), ws = winding_number(q, square);
          const auto got = inside_by_parity(q, out);
          if (!wl || !ws || !got) continue;
          const int w = *wl + *ws;
          const bool want = m.rule == FillRule::nonzero ? w != 0 : (w % 2) != 0;
          EXPECT_EQ(*got, want) << "q = (" << rational_to_string(q.x) << ", " << rational_to_string(q.y) << "), winding " << w;
          ++tested;
        }
      EXPECT_GE(tested, 12);
      break;
    }
  }
}

}  // namespace

TEST(ClipartLike, EveryKindIsFoundAndRepairedOrRejected) {
  for (DefectKind k : kAllDefectKinds)
    for (std::size_t index = 0; index < 4; ++index) {
      const MessyInstance m = generate_messy_instance(7, index, kCurves, &k);
      ASSERT_EQ(m.defects.size(), 1u);
      ASSERT_FALSE(check_input_assumptions(m.set).ok() && k != DefectKind::duplicate &&
                   k != DefectKind::reversed_duplicate && k != DefectKind::point_curve &&
                   k != DefectKind::overlap_nonzero && k != DefectKind::overlap_evenodd)
          << m.name << ": the injected " << to_string(k) << " is not seen by the exact check";
      const clean::CleanResult r = clean_instance(m);
      EXPECT_TRUE(r.passes_after) << m.name;
      EXPECT_TRUE(check_input_assumptions(r.set).ok()) << m.name << ": the output passes the exact Sec. 3.1 check";
      expect_repaired(m, m.defects.front(), r);
    }
}

TEST(ClipartLike, MixedInstancesEveryDefectFound) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t index = 0; index < 44; ++index) {
    const MessyInstance m = generate_messy_instance(3, index, 16);
    ASSERT_EQ(m.defects.size(), 3u);
    const clean::CleanResult r = clean_instance(m);
    ASSERT_TRUE(r.passes_after) << m.name;
    EXPECT_TRUE(check_input_assumptions(r.set).ok());
    for (const Defect& d : m.defects) {
      ++seen[to_string(d.kind)];
      std::set<long> named(d.curves.begin(), d.curves.end());
      named.insert(long(d.curve));
      EXPECT_FALSE(entries(r, expected_log_kinds(d.kind), named).empty())
          << m.name << ": " << to_string(d.kind) << " at curve " << d.curve << " not in the log";
    }
  }
  for (DefectKind k : kAllDefectKinds) EXPECT_GE(seen[to_string(k)], 2u) << to_string(k);
}

TEST(ClipartLike, DeterministicPerSeed) {
  for (std::size_t index : {0u, 1u, 2u, 3u, 9u}) {
    const MessyInstance a = generate_messy_instance(5, index, kCurves), b = generate_messy_instance(5, index, kCurves);
    EXPECT_EQ(curves_to_json(a.set), curves_to_json(b.set));
    ASSERT_EQ(a.defects.size(), b.defects.size());
    for (std::size_t k = 0; k < a.defects.size(); ++k) EXPECT_EQ(a.defects[k].parameters, b.defects[k].parameters);
    const MessyInstance c = generate_messy_instance(6, index, kCurves);
    EXPECT_NE(curves_to_json(a.set), curves_to_json(c.set));
  }
}

TEST(ClipartLike, CleanOutputRoundTripChangesNothing) {
  for (std::size_t index = 0; index < 8; ++index) {
    const MessyInstance m = generate_messy_instance(11, index, kCurves);
    const clean::CleanResult r = clean_instance(m);
    ASSERT_TRUE(r.passes_after);
    const clean::CleanResult again = clean::clean_curves(r.set, clean::find_input_loops(r.set), {m.rule});
    EXPECT_TRUE(again.log.empty()) << m.name << ": " << again.log.front().kind << " " << again.log.front().reason;
    EXPECT_EQ(curves_to_json(again.set), curves_to_json(r.set)) << m.name;
  }
}

// ------------------------------------------------ meshing the cleaned instances

template <class T>
class ClipartLikeMeshTest : public ::testing::Test {};
TYPED_TEST_SUITE(ClipartLikeMeshTest, bguard::test::AllVariants, bguard::test::VariantName);

TYPED_TEST(ClipartLikeMeshTest, CleanedInstancesMeshAndAreCertified) {
  using B = typename TypeParam::Backend;
  std::size_t meshed = 0, tried = 0;
  for (DefectKind k : kAllDefectKinds) {
    const MessyInstance m = generate_messy_instance(7, 0, kCurves, &k);
    const clean::CleanResult r = clean_instance(m);
    ASSERT_TRUE(r.passes_after);
    SCOPED_TRACE(m.name + " " + to_string(k));
    PipelineOptions opt;
    opt.construction = TypeParam::construction;
    if (k == DefectKind::overlap_evenodd) {
      // Loop XOR square: the two regions touch at the crossings (four
      // boundary pieces meet there), a pinched closed domain, which the
      // mesher refuses with the reason (BG Sec. 3.4 Remark "closed domain");
      // the same curves mesh as features of the bounding box.
      const auto closed = run_pipeline<B>(r.set, opt);
      ASSERT_FALSE(closed.ok);
      EXPECT_EQ(closed.failed_step, Step::input);
      EXPECT_NE(closed.reason.find("pinched domain"), std::string::npos) << closed.reason;
      opt.domain = DomainMode::bbox;
    }
    const auto res = run_pipeline<B>(r.set, opt);
    ++tried;
    if (std::is_same_v<B, ExactBackend>) {
      ASSERT_TRUE(res.ok) << step_name(res.failed_step) << ": " << res.reason;
    } else if (!res.ok) {
      EXPECT_NE(res.failed_step, Step::input) << "the cleaned input passes Sec. 3.1: " << res.reason;
      continue;
    }
    verify::VerifyOptions vo;
    vo.quality = false;
    if (!std::is_same_v<B, ExactBackend>) vo.conformance = verify::ConformanceMode::rounded;
    vo.domain = opt.domain;
    const auto rep = verify::verify_mesh(exact_copy(res.mesh), r.set, vo);
    EXPECT_TRUE(rep.certified()) << rep.summary();
    EXPECT_EQ(rep.regular, res.mesh.triangles.size());
    ++meshed;
  }
  EXPECT_EQ(tried, std::size(kAllDefectKinds));
  if (std::is_same_v<B, ExactBackend>) EXPECT_EQ(meshed, tried);
}
