#include "clean/work.hpp"

#include <algorithm>
#include <set>

#include "clean/curve_ops.hpp"
#include "core/svg_import.hpp"

namespace bguard::clean {

Work::Work(CurveSet input, CleanOptions o) : set(std::move(input)), opt(o) {
  pieces.reserve(set.curves.size());
  Rational x0, x1, y0, y1;
  bool first = true;
  for (std::size_t i = 0; i < set.curves.size(); ++i) {
    Piece p;
    p.curve = set.curves[i];
    p.source = long(i);
    pieces.push_back(std::move(p));
    for (const auto& q : euclidean_points(restricted(set.curves[i]))) {
      if (first || q.x < x0) x0 = q.x;
      if (first || q.x > x1) x1 = q.x;
      if (first || q.y < y0) y0 = q.y;
      if (first || q.y > y1) y1 = q.y;
      first = false;
    }
  }
  const double s = first ? 0.0 : to_double(std::max(Rational(x1 - x0), Rational(y1 - y0)));
  size = s > 0 ? s : 1.0;
}

std::size_t Work::add(InputCurve c, long source) {
  Piece p;
  p.curve = std::move(c);
  p.source = source;
  p.changed = true;
  pieces.push_back(std::move(p));
  return pieces.size() - 1;
}

void Work::replace(std::size_t k, std::vector<OrientedPiece> by) {
  pieces[k].alive = false;
  pieces[k].replaced_by = std::move(by);
}

std::vector<OrientedPiece> Work::expand(std::size_t k, bool reversed) const {
  std::vector<OrientedPiece> out;
  if (pieces[k].alive) {
    out.push_back({k, reversed});
    return out;
  }
  for (const auto& op : pieces[k].replaced_by) {
    auto sub = expand(op.piece, op.reversed);
    out.insert(out.end(), sub.begin(), sub.end());
  }
  if (reversed) {
    std::reverse(out.begin(), out.end());
    for (auto& op : out) op.reversed = !op.reversed;
  }
  return out;
}

std::vector<std::size_t> Work::live() const {
  std::vector<std::size_t> out;
  std::set<std::size_t> seen;
  for (std::size_t i = 0; i < set.curves.size(); ++i)
    for (const auto& op : expand(i))
      if (seen.insert(op.piece).second) out.push_back(op.piece);
  return out;
}

CurveSet Work::current(std::vector<std::size_t>* which) const {
  CurveSet s;
  s.source = set.source;
  s.format = "bguard-curves";
  s.domain = set.domain;
  const auto l = live();
  for (std::size_t k : l) s.curves.push_back(pieces[k].curve);
  if (which) *which = l;
  return s;
}

Change Work::change(const std::string& step, const std::string& kind, std::size_t k, const std::string& reason) const {
  Change c;
  c.step = step;
  c.kind = kind;
  c.curve = pieces[k].source;
  c.id = set.curves[std::size_t(c.curve)].id;
  if (pieces[k].changed) c.piece = pieces[k].curve.id;
  c.reason = reason;
  return c;
}

InputCheckResult Work::check(const CurveSet& s, std::size_t pairs_with_first) const {
  InputCheckOptions co;
  co.max_violations = 100000;
  co.cache = check_cache.get();
  co.pairs_with_first = pairs_with_first;
  return check_input_assumptions(s, co);
}

Rational Work::tolerance() const { return rational_from_double(opt.relative_tolerance) * rational_from_double(size); }

std::string curve_label(const Work& w, std::size_t piece) {
  const Piece& p = w.pieces[piece];
  std::string s = "curve " + std::to_string(p.source);
  const std::string& id = w.set.curves[std::size_t(p.source)].id;
  if (!id.empty() && id != std::to_string(p.source)) s += " (id \"" + id + "\")";
  if (p.changed) s += " piece \"" + p.curve.id + "\"";
  return s;
}

SvgCleanInput read_svg_for_clean(const std::string& path) {
  SvgCleanInput in;
  const std::vector<Shape> shapes = read_svg_shapes(path, SvgOptions{}, in.notes);
  OutlineOptions oo;
  oo.run_input_checks = false;
  ImportResult ir = outline_to_curves(shapes, path, oo);
  in.notes.merge(ir.notes);
  for (const Shape& s : shapes) in.rules.push_back(s.rule);
  for (const ImportedLoop& l : ir.loops) {
    if (l.curves == 0) continue;
    InputLoop L;
    L.shape = l.shape;
    for (std::size_t k = 0; k < l.curves; ++k) L.curves.push_back(l.first_curve + k);
    in.loops.push_back(std::move(L));
  }
  in.set = std::move(ir.set);
  return in;
}

}  // namespace bguard::clean
