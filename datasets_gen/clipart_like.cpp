// bguard gen clipart-like (datasets_gen/clipart.hpp): ABCD instances of BG
// Sec. 5.2 with the mess of BG Sec. 5.3's clip art injected, every defect
// recorded, so that the clean-up (clean/) can be tested on CI-sized data
// whose defects are known exactly.
//
// Each defect is one of the kinds the clean-up handles (docs/cli.md,
// "Clean-up"). Closed bases (A, B: one loop) get the kinds that keep the
// loop a closed chain and overlapping closed contours under a fill rule; the
// open bases (C, D, domain bbox) get the kinds that add dangling curves
// (crossings, zero-angle corners, collinear overlaps). Every number is exact
// (lattice rationals and their de Casteljau combinations), so an instance
// depends only on the seed and the index.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "core/curve_io.hpp"
#include "core/file_io.hpp"
#include "core/input_checks.hpp"
#include "core/loop_area.hpp"
#include "datasets_gen/clipart.hpp"
#include "datasets_gen/prng.hpp"

namespace bguard::gen {

namespace {

using Q = Rational;
using P2 = Vec2<Q>;

bool closed_base(const std::string& b) { return b == "A" || b == "B"; }

bool applies(DefectKind k, bool closed) {
  switch (k) {
    case DefectKind::point_curve:
    case DefectKind::irregular_start:
    case DefectKind::irregular_end:
    case DefectKind::duplicate:
    case DefectKind::reversed_duplicate: return true;
    case DefectKind::overlap_nonzero:
    case DefectKind::overlap_evenodd: return closed;
    case DefectKind::collinear_overlap:
    case DefectKind::crossing_exact:
    case DefectKind::crossing_irrational:
    case DefectKind::zero_angle: return !closed;
  }
  return false;
}

std::string pt(const P2& p) { return "(" + rational_to_string(p.x) + ", " + rational_to_string(p.y) + ")"; }

Q l1(const P2& v) { return abs(v.x) + abs(v.y); }

/// de Casteljau at 1/2: the point and the difference of the last two
/// intermediate points (parallel to the derivative there).
std::pair<P2, P2> mid_point_and_tangent(const std::vector<P2>& poles) {
  std::vector<P2> b = poles;
  const Q half(1, 2);
  while (b.size() > 2) {
    for (std::size_t i = 0; i + 1 < b.size(); ++i) b[i] = half * (b[i] + b[i + 1]);
    b.pop_back();
  }
  return {half * (b[0] + b[1]), b[1] - b[0]};
}

InputCurve line(const P2& a, const P2& b, const std::string& id) {
  InputCurve c;
  c.id = id;
  c.poles = {a, b};
  return c;
}

/// True iff the exact Sec. 3.1 check finds an intersection of a and b.
bool crosses(const InputCurve& a, const InputCurve& b) {
  CurveSet s;
  s.source = "clipart-like";
  s.domain = DomainMode::bbox;
  s.curves = {a, b};
  for (const auto& v : check_input_assumptions(s).violations)
    if (v.kind == ViolationKind::intersection) return true;
  return false;
}

GenParams base_params(const std::string& member, std::uint64_t seed, std::size_t curves, std::size_t index) {
  GenParams p;
  p.dataset = member;
  p.count = std::max<std::size_t>(1000, index + 1);
  p.seed = seed;
  p.curves = curves;
  const std::string err = validate(p);
  if (!err.empty()) throw std::invalid_argument(err);
  return p;
}

}  // namespace

const char* to_string(DefectKind k) {
  switch (k) {
    case DefectKind::point_curve: return "point_curve";
    case DefectKind::irregular_start: return "irregular_start";
    case DefectKind::irregular_end: return "irregular_end";
    case DefectKind::duplicate: return "duplicate";
    case DefectKind::reversed_duplicate: return "reversed_duplicate";
    case DefectKind::collinear_overlap: return "collinear_overlap";
    case DefectKind::crossing_exact: return "crossing_exact";
    case DefectKind::crossing_irrational: return "crossing_irrational";
    case DefectKind::zero_angle: return "zero_angle";
    case DefectKind::overlap_nonzero: return "overlap_nonzero";
    case DefectKind::overlap_evenodd: return "overlap_evenodd";
  }
  return "?";
}

std::vector<std::string> expected_log_kinds(DefectKind k) {
  switch (k) {
    case DefectKind::point_curve: return {"point_curve_dropped"};
    case DefectKind::irregular_start:
    case DefectKind::irregular_end: return {"irregular_chord", "irregular_straightened", "irregular_rejected"};
    case DefectKind::duplicate: return {"duplicate_merged"};
    case DefectKind::reversed_duplicate: return {"reversed_duplicate_merged"};
    case DefectKind::collinear_overlap: return {"collinear_overlap_merged"};
    case DefectKind::crossing_exact: return {"split_exact"};
    // The crossing parameter is a root of a cubic: no exact rational split
    // exists unless it is rational, so the split is a certified rounding.
    case DefectKind::crossing_irrational: return {"split_rounded", "split_exact"};
    case DefectKind::zero_angle: return {"zero_angle_chord"};
    // Nonzero: the pieces of each contour inside the other are inside the
    // union and dropped. Evenodd: every piece separates winding 1 from 0 or
    // 2, so all stay (the overlap becomes a hole) once split at the crossings.
    case DefectKind::overlap_nonzero: return {"union_dropped"};
    case DefectKind::overlap_evenodd: return {"split_rounded", "split_exact"};
  }
  return {};
}

MessyInstance generate_messy_instance(std::uint64_t seed, std::size_t index, std::size_t curves, const DefectKind* only) {
  static const char* members[4] = {"A", "B", "C", "D"};
  std::string member = members[index % 4];
  if (only && !applies(*only, closed_base(member)))
    member = closed_base(member) ? (index % 4 == 0 ? "C" : "D") : (index % 4 == 2 ? "A" : "B");
  const bool closed = closed_base(member);
  const GenParams gp = base_params(member, seed, curves, index / 4);
  Instance base = generate_instance(gp, index / 4);
  std::vector<InputCurve>& cs = base.set.curves;
  const std::size_t n = cs.size();

  std::uint64_t st = seed ^ 0xC1A9A27ull;
  st = splitmix64(st) ^ (std::uint64_t(index) * 0x9E3779B97F4A7C15ull);
  Rng rng(splitmix64(st));

  // Kinds: `only`, or three distinct applicable kinds (at most one overlapping contour).
  std::vector<DefectKind> kinds;
  if (only) {
    kinds.push_back(*only);
  } else {
    std::vector<DefectKind> pool;
    for (DefectKind k : kAllDefectKinds)
      if (applies(k, closed)) pool.push_back(k);
    // The kind of index i cycles (every kind in any 11 consecutive instances
    // of its base type), the other two are drawn.
    kinds.push_back(pool[(index / 4) % pool.size()]);
    while (kinds.size() < 3) {
      const DefectKind k = pool[rng.below(pool.size())];
      const bool overlap = k == DefectKind::overlap_nonzero || k == DefectKind::overlap_evenodd;
      bool clash = std::find(kinds.begin(), kinds.end(), k) != kinds.end();
      for (DefectKind o : kinds)
        clash = clash || (overlap && (o == DefectKind::overlap_nonzero || o == DefectKind::overlap_evenodd));
      if (!clash) kinds.push_back(k);
    }
  }
  // Distinct targets at least 3 apart (cyclically for a loop), so that no two
  // defects share a curve or a corner.
  std::vector<std::size_t> targets;
  for (std::size_t tries = 0; targets.size() < kinds.size(); ++tries) {
    if (tries > 10000) throw std::runtime_error("clipart-like: no room for the defects in " + base.name);
    const std::size_t t = std::size_t(rng.below(n));
    bool ok = true;
    for (std::size_t u : targets) {
      const std::size_t d = t > u ? t - u : u - t;
      ok = ok && std::min(d, n - d) >= 3;
    }
    if (ok) targets.push_back(t);
  }

  MessyInstance out;
  out.base = member;
  out.name = "clipart-like_" + std::string(4 - std::min<std::size_t>(4, std::to_string(index).size()), '0') +
             std::to_string(index);
  // Edits of base curves, insertions after base curves, and appended curves.
  std::vector<std::vector<InputCurve>> after(n);
  std::vector<std::vector<std::size_t>> after_defect(n);  // which defect each inserted curve belongs to
  std::vector<InputCurve> appended;
  std::vector<std::size_t> appended_defect;
  std::vector<long> changed_by(n, -1);
  for (std::size_t d = 0; d < kinds.size(); ++d) {
    const DefectKind k = kinds[d];
    const std::size_t i = targets[d];
    InputCurve& c = cs[i];
    Defect def;
    def.kind = k;
    def.target = long(i);
    const P2 p0 = c.poles.front(), pn = c.poles.back();
    const std::string cid = c.id;
    switch (k) {
      case DefectKind::point_curve: {
        InputCurve pc;
        pc.id = "point-after-" + cid;
        pc.poles.assign(c.poles.size(), pn);
        def.parameters = "degree " + std::to_string(c.degree()) + " curve with every control point at " + pt(pn) +
                         " (the end of curve " + cid + "), inserted after it";
        after[i].push_back(pc);
        after_defect[i].push_back(d);
        break;
      }
      case DefectKind::irregular_start:
        def.parameters = "p1 := p0 = " + pt(p0) + " (was " + pt(c.poles[1]) + ")";
        c.poles[1] = p0;
        changed_by[i] = long(d);
        break;
      case DefectKind::irregular_end: {
        const std::size_t m = c.poles.size() - 2;
        def.parameters = "p" + std::to_string(m) + " := p" + std::to_string(m + 1) + " = " + pt(pn) + " (was " +
                         pt(c.poles[m]) + ")";
        c.poles[m] = pn;
        changed_by[i] = long(d);
        break;
      }
      case DefectKind::duplicate:
      case DefectKind::reversed_duplicate: {
        InputCurve dup = c;
        const bool rev = k == DefectKind::reversed_duplicate;
        dup.id = (rev ? "reversed-copy-of-" : "copy-of-") + cid;
        if (rev) std::reverse(dup.poles.begin(), dup.poles.end());
        def.parameters = std::string(rev ? "a reversed" : "an exact") + " copy of curve " + cid + ", appended";
        appended.push_back(dup);
        appended_defect.push_back(d);
        break;
      }
      case DefectKind::collinear_overlap: {
        // The curve becomes its chord (a line) and a second line covers the
        // chord's middle half: two straight pieces overlapping on one line.
        const P2 a = p0 + Q(1, 4) * (pn - p0), b = p0 + Q(3, 4) * (pn - p0);
        def.parameters = "curve " + cid + " replaced by its chord " + pt(p0) + " - " + pt(pn) + "; line " + pt(a) +
                         " - " + pt(b) + " appended (overlapping its middle half)";
        c = line(p0, pn, cid);
        changed_by[i] = long(d);
        appended.push_back(line(a, b, "overlap-of-" + cid));
        appended_defect.push_back(d);
        break;
      }
      case DefectKind::crossing_exact:
      case DefectKind::crossing_irrational: {
        const auto [m, tan] = mid_point_and_tangent(c.poles);
        const P2 nrm = perp(tan);
        const Q s = l1(pn - p0) / (Q(8) * l1(nrm));
        if (k == DefectKind::crossing_exact) {
          // Through c(1/2) along the normal: crossing at parameter 1/2 of both (rational).
          const InputCurve L = line(m - s * nrm, m + s * nrm, "crossing-" + cid);
          def.parameters = "line " + pt(L.poles[0]) + " - " + pt(L.poles[1]) + " through c(1/2) = " + pt(m) +
                           " along the normal";
          appended.push_back(L);
        } else {
          // Moved along the tangent: the crossing parameter is a root of a
          // cubic (generically irrational). Shrink the move until it crosses.
          Q e(1, 8);
          InputCurve L;
          for (int tries = 0; tries < 8; ++tries, e /= 2) {
            const P2 mm = m + e * tan;
            L = line(mm - s * nrm, mm + s * nrm, "crossing-" + cid);
            if (crosses(c, L)) break;
          }
          def.parameters = "line " + pt(L.poles[0]) + " - " + pt(L.poles[1]) + " along the normal at c(1/2) + " +
                           rational_to_string(e) + " (b1 - b0) of the de Casteljau midpoint step";
          appended.push_back(L);
        }
        appended_defect.push_back(d);
        break;
      }
      case DefectKind::zero_angle: {
        // A line leaving p0 along the curve's tangent there (p1 - p0): the
        // two meet at p0 at angle zero (BG Sec. 3.1 (b)).
        const P2 b = p0 + Q(1, 4) * (c.poles[1] - p0);
        def.parameters = "line " + pt(p0) + " - " + pt(b) + " along the tangent of curve " + cid + " at its start";
        appended.push_back(line(p0, b, "tangent-at-" + cid));
        appended_defect.push_back(d);
        break;
      }
      case DefectKind::overlap_nonzero:
      case DefectKind::overlap_evenodd: {
        // A square about the loop's vertex at the start of curve i (on the
        // loop, so the two contours cross), oriented as the loop; the loop
        // and the square are filled by the rule (BG Sec. 3.4 Remark "closed domain").
        const InputCurve& prev = cs[(i + n - 1) % n];
        const Q h = std::min(l1(pn - p0), l1(prev.poles.back() - prev.poles.front())) / Q(8);
        Q area = 0;
        for (const auto& cc : cs) area += integral_x_dy(cc.poles);
        const bool ccw = sgn(area) > 0;
        std::vector<P2> sq = {p0 + P2{-h, -h}, p0 + P2{h, -h}, p0 + P2{h, h}, p0 + P2{-h, h}};
        if (!ccw) std::reverse(sq.begin(), sq.end());
        out.rule = k == DefectKind::overlap_nonzero ? FillRule::nonzero : FillRule::evenodd;
        def.parameters = std::string("square of half-side ") + rational_to_string(h) + " about " + pt(p0) + ", " +
                         (ccw ? "counter-clockwise" : "clockwise") + " as the loop, appended as a closed loop; fill rule " +
                         to_string(out.rule);
        for (int e = 0; e < 4; ++e) {
          appended.push_back(line(sq[e], sq[(e + 1) % 4], "square-" + cid + "." + std::to_string(e)));
          appended_defect.push_back(d);
        }
        break;
      }
    }
    out.defects.push_back(def);
  }
  // Assemble in file order; record the written positions.
  CurveSet& s = out.set;
  s = base.set;
  s.curves.clear();
  s.source = out.name + ".json";
  for (std::size_t i = 0; i < n; ++i) {
    if (changed_by[i] >= 0) {
      out.defects[std::size_t(changed_by[i])].curve = s.curves.size();
      out.defects[std::size_t(changed_by[i])].curves.push_back(s.curves.size());
    }
    s.curves.push_back(cs[i]);
    for (std::size_t k = 0; k < after[i].size(); ++k) {
      Defect& d = out.defects[after_defect[i][k]];
      d.curve = s.curves.size();
      d.curves.push_back(s.curves.size());
      s.curves.push_back(after[i][k]);
    }
  }
  std::vector<bool> has_appended(out.defects.size(), false);
  for (std::size_t k = 0; k < appended.size(); ++k) {
    Defect& d = out.defects[appended_defect[k]];
    // The defect's curve is the appended one (the later of a pair, which the
    // clean-up's log names); for a contour its first line.
    const bool contour = d.kind == DefectKind::overlap_nonzero || d.kind == DefectKind::overlap_evenodd;
    if (!contour || !has_appended[appended_defect[k]]) d.curve = s.curves.size();
    has_appended[appended_defect[k]] = true;
    d.curves.push_back(s.curves.size());
    s.curves.push_back(appended[k]);
  }
  return out;
}

WriteSummary write_clipart_like(std::uint64_t seed, std::size_t count, std::size_t curves, const std::string& out_dir,
                                int jobs) {
  using json = nlohmann::json;
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out_dir);
  std::vector<MessyInstance> inst(count);
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr err;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        MessyInstance m = generate_messy_instance(seed, i, curves);
        write_file_atomically((std::filesystem::path(out_dir) / (m.name + ".json")).string(), curves_to_json(m.set));
        m.set.curves.shrink_to_fit();
        inst[i] = std::move(m);
      } catch (...) {
        std::lock_guard<std::mutex> lk(mu);
        if (!err) err = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> th;
  for (int j = 1; j < std::max(1, std::min<int>(jobs, int(count))); ++j) th.emplace_back(worker);
  worker();
  for (auto& t : th) t.join();
  if (err) std::rethrow_exception(err);

  json m;
  m["format"] = "bguard-clipart-like-manifest";
  m["version"] = 1;
  m["dataset"] = "clipart-like";
  m["description"] = "ABCD instances (BG Sec. 5.2) with injected clip-art mess (BG Sec. 5.3); every defect recorded";
  m["generator"] = "bguard gen clipart-like";
  m["generator_version"] = kGeneratorVersion;
  m["seed"] = seed;
  m["parameters"] = {{"count", count}, {"curves", curves}};
  json arr = json::array();
  WriteSummary s;
  std::map<std::string, std::size_t> by_kind;
  for (const auto& x : inst) {
    json e;
    e["file"] = x.name + ".json";
    e["base"] = x.base;
    e["curves"] = x.set.curves.size();
    e["domain"] = to_string(x.set.domain);
    e["fill_rule"] = to_string(x.rule);
    json ds = json::array();
    for (const auto& d : x.defects) {
      ds.push_back({{"kind", to_string(d.kind)},
                    {"curve", d.curve},
                    {"curves", d.curves},
                    {"target", d.target},
                    {"parameters", d.parameters},
                    {"expected_log_kinds", expected_log_kinds(d.kind)}});
      ++by_kind[to_string(d.kind)];
    }
    e["defects"] = ds;
    arr.push_back(std::move(e));
    s.curves += x.set.curves.size();
  }
  m["totals"] = {{"instances", count}, {"curves", s.curves}, {"defects_by_kind", by_kind}};
  m["instances"] = arr;
  write_file_atomically((std::filesystem::path(out_dir) / "manifest.json").string(), m.dump(1) + "\n");
  s.instances = count;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace bguard::gen
