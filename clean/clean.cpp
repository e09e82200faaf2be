#include "clean/clean.hpp"

#include <nlohmann/json.hpp>
#include <set>

#include "clean/approximate_rational.hpp"
#include "clean/curve_ops.hpp"
#include "clean/degenerate_curves.hpp"
#include "clean/double_coordinates.hpp"
#include "clean/duplicates.hpp"
#include "clean/fill_union.hpp"
#include "clean/intersections.hpp"
#include "clean/zero_angles.hpp"
#include "core/input_checks.hpp"

namespace bguard::clean {

namespace {

/// Final certification (header comment of clean.hpp).
void certify(Work& w) {
  for (std::size_t round = 0; round <= w.pieces.size(); ++round) {
    std::vector<std::size_t> which;
    const CurveSet cur = w.current(&which);
    const InputCheckResult chk = w.check(cur);
    if (chk.ok()) return;
    std::set<std::size_t> rejected;
    for (const Violation& v : chk.violations) {
      // The later curve of a pair is rejected (the earlier one stays: files list outer contours first).
      const std::size_t k = which[std::size_t(v.curve_b >= 0 ? v.curve_b : v.curve_a)];
      if (v.curve_b >= 0 && (rejected.count(which[std::size_t(v.curve_a)]) || rejected.count(k))) continue;
      if (!rejected.insert(k).second) continue;
      Change c = w.change("certify", "rejected", k, "still violates BG Sec. 3.1 after the clean-up: " + v.message +
                                                        "; rejected (not in the output)");
      if (v.curve_b >= 0 && v.curve_b != v.curve_a) {
        c.other = w.pieces[which[std::size_t(v.curve_a)]].source;
        c.other_id = w.set.curves[std::size_t(c.other)].id;
      }
      c.rejected = true;
      w.note(c);
    }
    for (std::size_t k : rejected) w.replace(k, {});
  }
}

}  // namespace

std::vector<InputLoop> find_input_loops(const CurveSet& set) {
  std::vector<InputLoop> out;
  if (set.domain == DomainMode::bbox) return out;
  const std::size_t n = set.curves.size();
  std::vector<Vec2<Rational>> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const HomogeneousCurve h = restricted(set.curves[i]);
    a[i] = first_point(h);
    b[i] = last_point(h);
  }
  auto usable = [&](std::size_t i) { return set.curves[i].role != CurveRole::feature; };
  std::size_t i = 0;
  while (i < n) {
    if (!usable(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (b[j] != a[i] && j + 1 < n && usable(j + 1) && b[j] == a[j + 1]) ++j;
    if (b[j] == a[i]) {
      InputLoop L;
      for (std::size_t k = i; k <= j; ++k) L.curves.push_back(k);
      out.push_back(std::move(L));
    }
    i = j + 1;
  }
  return out;
}

CleanResult clean_curves(const CurveSet& set, const std::vector<InputLoop>& loops, const std::vector<FillRule>& rules,
                         const CleanOptions& opt) {
  CleanResult r;
  r.input_curves = set.curves.size();
  r.loops = loops.size();
  Work w(set, opt);
  {
    const InputCheckResult before = w.check(set);
    for (const auto& v : before.violations) ++r.violations_before[to_string(v.kind)];
  }
  w.loops = loops;
  w.shape_rules = rules;
  approximate_rational_curves(w);  // before the others: they handle what it changes
  drop_degenerate_curves(w);
  repair_irregular_curves(w);
  merge_duplicates(w);
  merge_collinear_overlaps(w);
  split_at_intersections(w);
  resolve_zero_angles(w);
  union_filled_loops(w);
  certify(w);
  round_coordinates_to_doubles(w);  // after certify: rounds only a set that passes, and only if it still passes
  r.set = w.current();
  r.set.format = set.format;
  r.log = w.log;
  for (const auto& c : r.log) ++r.counts[c.kind];
  r.passes_after = w.check(r.set).ok();
  return r;
}

std::string clean_log_json(const CleanResult& r, const std::string& source, const std::string& output) {
  using nlohmann::json;
  json j;
  j["format"] = "bguard-clean-log";
  j["version"] = 1;
  j["source"] = source;
  j["output"] = output;
  j["input_curves"] = r.input_curves;
  j["output_curves"] = r.set.curves.size();
  j["loops"] = r.loops;
  j["input_check_before"] = r.violations_before;
  j["input_check_after"] = r.passes_after ? "passed" : "failed";
  j["counts"] = r.counts;
  json changes = json::array();
  for (const Change& c : r.log) {
    json e = {{"step", c.step}, {"kind", c.kind}, {"curve", c.curve}, {"id", c.id}, {"reason", c.reason},
              {"rejected", c.rejected}};
    if (!c.piece.empty()) e["piece"] = c.piece;
    if (c.other >= 0) {
      e["other"] = c.other;
      e["other_id"] = c.other_id;
    }
    if (c.displacement) e["displacement_bound"] = *c.displacement;
    changes.push_back(std::move(e));
  }
  j["changes"] = changes;
  return j.dump(1) + "\n";
}

}  // namespace bguard::clean
