#include "core/outline.hpp"

#include "core/loop_area.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/input_checks.hpp"
#include "core/rational_bezier.hpp"

namespace bguard {

const char* to_string(FillRule r) { return r == FillRule::nonzero ? "nonzero" : "evenodd"; }

void ImportNotes::add(const std::string& kind, const std::string& where, bool warning) {
  Entry& e = kinds[kind];
  if (e.count++ == 0) e.first = where;
  e.warning = e.warning || warning;
}

void ImportNotes::merge(const ImportNotes& other) {
  for (const auto& [kind, e] : other.kinds) {
    Entry& dst = kinds[kind];
    if (dst.count == 0) dst.first = e.first;
    dst.count += e.count;
    dst.warning = dst.warning || e.warning;
  }
}

bool ImportNotes::has_warnings() const {
  return std::any_of(kinds.begin(), kinds.end(), [](const auto& k) { return k.second.warning; });
}

std::vector<std::string> ImportNotes::lines() const {
  std::vector<std::string> out;
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [kind, e] : kinds)
      if (e.warning == (pass == 0))
        out.push_back(std::string(e.warning ? "warning: " : "note: ") + std::to_string(e.count) + " x " + kind +
                      " (first: " + e.first + ")");
  return out;
}

namespace {

HomogeneousCurve to_homogeneous(const OutlineSegment& s) {
  HomogeneousCurve h;
  h.xy = s.poles;
  h.w.assign(s.poles.size(), Rational(1));
  if (!s.weights.empty())
    for (std::size_t i = 0; i < s.poles.size(); ++i) {
      h.xy[i] = {Rational(s.poles[i].x * s.weights[i]), Rational(s.poles[i].y * s.weights[i])};
      h.w[i] = s.weights[i];
    }
  return h;
}

bool is_polynomial(const OutlineSegment& s) {
  return s.weights.empty() ||
         std::all_of(s.weights.begin(), s.weights.end(), [&](const Rational& w) { return w == s.weights.front(); });
}


bool point_like(const OutlineSegment& s) {
  return std::all_of(s.poles.begin(), s.poles.end(), [&](const auto& p) { return p == s.poles.front(); });
}

bool admissible(const Rational& v) {
  static const Rational hi = *parse_decimal("1e100"), lo = *parse_decimal("1e-100");
  return v == 0 || (abs(v) <= hi && abs(v) >= lo);
}

bool fills(FillRule rule, int w) { return rule == FillRule::nonzero ? w != 0 : (w % 2 != 0); }

}  // namespace

bool winding_number(const Vec2<Rational>& q, const std::vector<OutlineSegment>& chain, int& w, int max_depth) {
  std::vector<HomogeneousCurve> hs;
  hs.reserve(chain.size());
  for (const auto& s : chain) hs.push_back(to_homogeneous(s));
  const auto r = bguard::winding_number(q, hs, max_depth);  // core/loop_area.hpp
  w = r.value_or(0);
  return r.has_value();
}

int orientation(const std::vector<OutlineSegment>& chain, int max_rounds) {
  // Green: area = sum of the integrals of x dy. Polynomial segments exactly;
  // rational ones by core/loop_area.hpp's enclosure, bisected until the sign
  // is certain (at most 2^min(max_rounds, 16) pieces per rational segment).
  Rational exact = 0;
  std::vector<HomogeneousCurve> rational;
  for (const auto& s : chain) {
    if (is_polynomial(s)) exact += integral_x_dy(s.poles);
    else rational.push_back(to_homogeneous(s));
  }
  if (rational.empty()) return sgn(exact);
  const std::size_t budget = rational.size() * (std::size_t(1) << std::min(max_rounds, 16));
  return area_sign(exact, std::move(rational), budget).value_or(0);
}

ImportResult outline_to_curves(const std::vector<Shape>& shapes, const std::string& source, const OutlineOptions& opt) {
  ImportResult res;
  res.shapes = shapes.size();
  res.set.source = source;
  res.set.format = "bguard-curves";
  res.set.domain = opt.as == ImportAs::fill ? DomainMode::closed : DomainMode::bbox;

  struct Loop {
    std::size_t shape, subpath;
    std::vector<OutlineSegment> segs;
    int orient = 0;
  };
  std::vector<Loop> loops;
  auto label = [&](std::size_t s, std::size_t p) { return shapes[s].element + ", subpath " + std::to_string(p); };

  for (std::size_t s = 0; s < shapes.size(); ++s)
    for (std::size_t p = 0; p < shapes[s].subpaths.size(); ++p) {
      const Subpath& sp = shapes[s].subpaths[p];
      Loop L{s, p, {}, 0};
      for (const auto& seg : sp.segments) {
        for (const auto& pt : seg.poles)
          if (!admissible(pt.x) || !admissible(pt.y))
            throw InputError(source, -1, "",
                             label(s, p) + ": coordinate (" + std::to_string(pt.x.get_d()) + ", " +
                                 std::to_string(pt.y.get_d()) +
                                 ") is outside the admissible range (0 or 1e-100 <= |x| <= 1e100, docs/formats.md)");
        ++res.segments;
        if (point_like(seg)) {
          res.notes.add("point-like segment left out (all control points equal)", label(s, p), false);
          continue;
        }
        L.segs.push_back(seg);
      }
      if (L.segs.empty()) continue;
      if (opt.as == ImportAs::fill) {
        const Vec2<Rational> start = L.segs.front().poles.front(), end = L.segs.back().poles.back();
        if (start != end) {
          L.segs.push_back(OutlineSegment{{end, start}, {}});
          res.notes.add(sp.closed ? "closed subpath: closing line added"
                                  : "open subpath closed by a straight line for filling (SVG fill semantics)",
                        label(s, p), false);
        }
      }
      loops.push_back(std::move(L));
    }

  auto emit = [&](const Loop& L, CurveRole role) {
    for (std::size_t i = 0; i < L.segs.size(); ++i) {
      InputCurve c;
      c.id = shapes[L.shape].element + ":" + std::to_string(L.subpath) + "." + std::to_string(i);
      c.role = role;
      c.poles = L.segs[i].poles;
      if (!is_polynomial(L.segs[i])) {
        c.weights = L.segs[i].weights;
        ++res.rational_segments;
      }
      res.set.curves.push_back(std::move(c));
    }
  };

  if (opt.as == ImportAs::curves) {
    for (const auto& L : loops) {
      ImportedLoop info{L.shape, L.subpath, res.set.curves.size(), L.segs.size(), 0, false, false, "boundary"};
      emit(L, CurveRole::boundary);
      res.loops.push_back(info);
    }
  } else {
    for (auto& L : loops) L.orient = orientation(L.segs);
    // Per loop, once: its curves in homogeneous form and the box of its
    // control points. A point strictly outside that box is outside every
    // curve's control box, so winding_number() would return the loop's own
    // control polygon, a closed polygon whose box excludes the point: winding
    // 0, decided. The test below skips those loops with that same answer
    // (clip art has hundreds of loops; most are far from any given vertex).
    struct LoopGeom {
      std::vector<HomogeneousCurve> hs;
      Rational x0, y0, x1, y1;
    };
    std::vector<LoopGeom> geom(loops.size());
    for (std::size_t m = 0; m < loops.size(); ++m) {
      LoopGeom& g = geom[m];
      const Vec2<Rational>& p0 = loops[m].segs.front().poles.front();
      g.x0 = g.x1 = p0.x;
      g.y0 = g.y1 = p0.y;
      for (const auto& s : loops[m].segs) {
        g.hs.push_back(to_homogeneous(s));
        for (const auto& p : s.poles) {
          if (p.x < g.x0) g.x0 = p.x;
          if (p.x > g.x1) g.x1 = p.x;
          if (p.y < g.y0) g.y0 = p.y;
          if (p.y > g.y1) g.y1 = p.y;
        }
      }
    }
    auto loop_winding = [&](const Vec2<Rational>& q, std::size_t m, int& w) {
      const LoopGeom& g = geom[m];
      w = 0;
      if (q.x < g.x0 || q.x > g.x1 || q.y < g.y0 || q.y > g.y1) return true;
      const auto r = bguard::winding_number(q, g.hs, 64);  // winding_number(q, segs, w)'s default depth
      w = r.value_or(0);
      return r.has_value();
    };
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const Loop& L = loops[l];
      ImportedLoop info{L.shape, L.subpath, res.set.curves.size(), 0, L.orient, false, false, ""};
      if (L.orient == 0) {
        info.role = "dropped: encloses zero area (or its sign is undecided)";
        res.notes.add("subpath enclosing zero (or undecidable) area left out", label(L.shape, L.subpath), true);
        res.loops.push_back(info);
        continue;
      }
      // Windings of every shape just outside L: those of a vertex of L around
      // the other loops. A vertex on another loop (touching or crossing
      // loops) cannot decide; the next vertex is tried.
      std::map<std::size_t, int> outside;
      bool decided = false;
      for (std::size_t v = 0; v < L.segs.size() && !decided; ++v) {
        const Vec2<Rational> q = L.segs[v].poles.front();
        outside.clear();
        decided = true;
        for (std::size_t m = 0; m < loops.size() && decided; ++m) {
          if (m == l || loops[m].orient == 0) continue;
          int w = 0;
          if (!loop_winding(q, m, w)) decided = false;
          else if (w) outside[loops[m].shape] += w;
        }
      }
      if (!decided)
        res.notes.add("loop nesting undecided: every vertex lies on another loop (touching or overlapping loops)",
                      label(L.shape, L.subpath), true);
      std::map<std::size_t, int> inside = outside;
      inside[L.shape] += L.orient;
      auto filled = [&](const std::map<std::size_t, int>& w) {
        return std::any_of(w.begin(), w.end(), [&](const auto& sw) { return fills(shapes[sw.first].rule, sw.second); });
      };
      info.filled_inside = filled(inside);
      info.filled_outside = filled(outside);
      if (info.filled_inside != info.filled_outside) {
        info.role = "boundary";
        emit(L, CurveRole::boundary);
      } else if (info.filled_inside) {
        info.role = "interface";
        res.notes.add("loop with the filled region on both sides written as an interface curve (fill rule)",
                      label(L.shape, L.subpath), false);
        emit(L, CurveRole::interface);
      } else {
        info.role = "dropped: unfilled on both sides (fill rule)";
        res.notes.add("loop with no filled side left out (fill rule)", label(L.shape, L.subpath), false);
      }
      info.curves = res.set.curves.size() - info.first_curve;
      res.loops.push_back(info);
    }
  }
  if (res.set.curves.empty())
    throw InputError(source, -1, "",
                     opt.as == ImportAs::fill ? "nothing to import: no filled region (no closed subpath with area)"
                                              : "nothing to import: no segments");
  if (opt.run_input_checks) {
    InputCheckOptions co;
    co.max_violations = 1000;
    const InputCheckResult chk = check_input_assumptions(res.set, co);
    res.checked = true;
    for (const auto& v : chk.violations) {
      const std::string kind = to_string(v.kind);
      if (res.check_counts[kind]++ == 0) res.check_messages.push_back(v.message);
    }
  }
  return res;
}

std::string import_log_json(const ImportResult& r, const std::string& source) {
  using nlohmann::json;
  json j;
  j["format"] = "bguard-import-log";
  j["version"] = 1;
  j["source"] = source;
  j["shapes"] = r.shapes;
  j["segments"] = r.segments;
  j["curves"] = r.set.curves.size();
  j["rational_curves"] = r.rational_segments;
  j["domain"] = to_string(r.set.domain);
  json notes = json::array();
  for (const auto& [kind, e] : r.notes.kinds)
    notes.push_back({{"kind", kind}, {"warning", e.warning}, {"count", e.count}, {"first", e.first}});
  j["notes"] = notes;
  json loops = json::array();
  for (const auto& l : r.loops)
    loops.push_back({{"shape", l.shape}, {"subpath", l.subpath}, {"first_curve", l.first_curve}, {"curves", l.curves},
                     {"orientation", l.orientation}, {"filled_inside", l.filled_inside},
                     {"filled_outside", l.filled_outside}, {"role", l.role}});
  j["loops"] = loops;
  if (r.checked) {
    j["input_checks"] = {{"violations", r.check_counts}, {"first_messages", r.check_messages}};
  }
  return j.dump(1) + "\n";
}

}  // namespace bguard
