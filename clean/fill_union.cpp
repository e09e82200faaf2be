#include "clean/fill_union.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <set>

#include "clean/curve_ops.hpp"
#include "core/input_checks.hpp"
#include "core/loop_area.hpp"

namespace bguard::clean {

namespace {

Rational pow2(int k) { return Rational(mpz_class(1), mpz_class(1) << k); }

HomogeneousCurve oriented(const Work& w, const OrientedPiece& op) {
  const HomogeneousCurve h = restricted(w.pieces[op.piece].curve);
  return op.reversed ? reversed(h) : h;
}

bool fills(FillRule r, int wn) { return r == FillRule::nonzero ? wn != 0 : (wn % 2 != 0); }

struct Box {
  Rational x0, y0, x1, y1;
};
Box box_of(const Poly<Rational>& p) {
  Box b{p[0].x, p[0].y, p[0].x, p[0].y};
  for (const auto& q : p) {
    b.x0 = std::min(b.x0, q.x);
    b.y0 = std::min(b.y0, q.y);
    b.x1 = std::max(b.x1, q.x);
    b.y1 = std::max(b.y1, q.y);
  }
  return b;
}
bool overlap(const Box& a, const Box& b) { return !(a.x1 < b.x0 || b.x1 < a.x0 || a.y1 < b.y0 || b.y1 < a.y0); }
/// A box's corners as doubles (mpq_get_d: monotone, so a strict order of the
/// doubles is the same strict order of the exact corners).
struct DBox {
  double x0, y0, x1, y1;
};
DBox dbox(const Box& b) { return {to_double(b.x0), to_double(b.y0), to_double(b.x1), to_double(b.y1)}; }
/// Certainly disjoint (then overlap() is false); otherwise undecided.
bool apart(const DBox& a, const DBox& b) { return a.x1 < b.x0 || b.x1 < a.x0 || a.y1 < b.y0 || b.y1 < a.y0; }

/// Two points on either side of piece k, certified (header comment).
bool side_points(const Work& w, const std::vector<std::size_t>& live, const std::vector<Box>& boxes,
                 const std::vector<DBox>& dboxes, std::size_t k, Vec2<Rational>& qp, Vec2<Rational>& qm) {
  const HomogeneousCurve h = restricted(w.pieces[k].curve);
  auto [L, R] = bisect(h);
  const Poly<Rational> pl = euclidean_points(L);
  const Vec2<Rational> m = pl.back();
  Vec2<Rational> tangent{Rational(0), Rational(0)};
  for (std::size_t i = pl.size() - 1; i-- > 0 && sgn(tangent.x) == 0 && sgn(tangent.y) == 0;) tangent = m - pl[i];
  if (sgn(tangent.x) == 0 && sgn(tangent.y) == 0) return false;
  const Rational scale = box_size(h) / l1_norm(tangent);
  const Vec2<Rational> n = perp(tangent) * scale;
  for (int e = 3; e <= 40; ++e) {
    qp = m + n * pow2(e);
    qm = m - n * pow2(e);
    CurveSet local;
    local.source = w.set.source;
    local.curves.push_back(make_curve(L, "half0", CurveRole::boundary));
    local.curves.push_back(make_curve(R, "half1", CurveRole::boundary));
    local.curves.push_back(make_line(m, qp, "side+", CurveRole::boundary));
    local.curves.push_back(make_line(m, qm, "side-", CurveRole::boundary));
    const Box sb = box_of({qp, qm});
    // The neighbours: every live piece's box against the segments' box. The
    // exact comparisons multiply large numerators and denominators (qp, qm
    // are m +- n 2^-e), and this scan runs for every try of every piece: on
    // clip art with thousands of pieces it was most of the union's time
    // (fireworks_ganson3.svg, perf). Doubles decide the boxes that are
    // certainly apart; the rest are compared exactly (the same neighbours).
    const DBox dsb = dbox(sb);
    for (std::size_t i = 0; i < live.size(); ++i)
      if (live[i] != k && !apart(dboxes[i], dsb) && overlap(boxes[i], sb))
        local.curves.push_back(w.pieces[live[i]].curve);
    // Only the pairs with the four new curves are asked about (the same
    // answers for them; the neighbours' own pairs are not this test's).
    const InputCheckResult chk = w.check(local, 4);
    const bool clear = std::none_of(chk.violations.begin(), chk.violations.end(), [](const Violation& v) {
      return v.curve_a <= 3 || (v.curve_b >= 0 && v.curve_b <= 3);
    });
    if (clear) return true;
  }
  return false;
}

/// Contribution of the edge a -> b to loop_area's winding number around q
/// (the same half-open rule: edges crossing y = q.y to the right of q).
int edge_crossing(const Vec2<Rational>& a, const Vec2<Rational>& b, const Vec2<Rational>& q) {
  const bool up = a.y <= q.y && b.y > q.y, down = b.y <= q.y && a.y > q.y;
  if (!up && !down) return 0;
  const int o = sgn(Rational((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)));
  return up && o > 0 ? 1 : (down && o < 0 ? -1 : 0);
}

struct SubCurve;

/// One loop's curves with their control polygons and boxes, for windings.
struct LoopGeom {
  std::vector<HomogeneousCurve> curves;
  std::vector<Poly<Rational>> points;
  std::vector<Box> boxes;
  std::optional<Box> box;
  std::vector<std::unique_ptr<SubCurve>> trees;  ///< per curve, built on first use (loop_winding)
};

/// The crossings of the homotopic polygon of h (loop_area.cpp's
/// homotopic_polygon: sub-curves bisected until their control boxes exclude
/// q) with the ray from q, the same half-open rule.
std::optional<int> curve_crossings(const HomogeneousCurve& h, const Poly<Rational>& p, const Vec2<Rational>& q, int depth) {
  const Box b = box_of(p);
  if (b.y0 > q.y || b.y1 <= q.y || b.x1 < q.x) return 0;  // no edge crosses y = q.y right of q
  if (q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1) {
    int w = 0;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) w += edge_crossing(p[k], p[k + 1], q);
    return w;
  }
  if (depth >= 200) return std::nullopt;  // q on or extremely close to h (loop_area's default depth)
  auto [l, r] = bisect(h);
  const auto a = curve_crossings(l, euclidean_points(l), q, depth + 1);
  if (!a) return std::nullopt;
  const auto c = curve_crossings(r, euclidean_points(r), q, depth + 1);
  if (!c) return std::nullopt;
  return *a + *c;
}

/// A curve's bisection tree, built on demand and kept for the whole union:
/// every side point asks the same loops' curves, and near a piece its
/// neighbours (and the piece's own loop) are bisected along the same first
/// levels for every side point and every try of side_points(). The nodes hold
/// exactly the sub-curves curve_crossings() would compute again (the same
/// exact numbers, so the same crossings); levels from kTreeDepth on are
/// computed and dropped as before, which bounds the memory kept.
struct SubCurve {
  HomogeneousCurve h;
  Poly<Rational> p;
  Box b;
  std::unique_ptr<SubCurve> l, r;
};
constexpr int kTreeDepth = 16;
std::unique_ptr<SubCurve> sub_curve(HomogeneousCurve h) {
  auto s = std::make_unique<SubCurve>();
  s->p = euclidean_points(h);
  s->b = box_of(s->p);
  s->h = std::move(h);
  return s;
}

/// curve_crossings() on a node of the tree: the same recursion, with the
/// first kTreeDepth levels kept.
std::optional<int> tree_crossings(SubCurve& s, const Vec2<Rational>& q, int depth) {
  if (depth >= kTreeDepth) return curve_crossings(s.h, s.p, q, depth);
  const Box& b = s.b;
  if (b.y0 > q.y || b.y1 <= q.y || b.x1 < q.x) return 0;
  if (q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1) {
    int w = 0;
    for (std::size_t k = 0; k + 1 < s.p.size(); ++k) w += edge_crossing(s.p[k], s.p[k + 1], q);
    return w;
  }
  if (depth >= 200) return std::nullopt;  // as in curve_crossings (unreachable while kTreeDepth < 200)
  if (!s.l) {
    auto [l, r] = bisect(s.h);
    s.l = sub_curve(std::move(l));
    s.r = sub_curve(std::move(r));
  }
  const auto a = tree_crossings(*s.l, q, depth + 1);
  if (!a) return std::nullopt;
  const auto c = tree_crossings(*s.r, q, depth + 1);
  if (!c) return std::nullopt;
  return *a + *c;
}

/// loop_area's winding_number(q, chain), the same number, curve by curve:
/// the polygon's edges are the curves' own (each sub-curve's last point
/// starts the next), so the sum of crossings splits over the curves; a
/// curve whose box lies wholly above, below or left of q contributes none.
std::optional<int> loop_winding(const Vec2<Rational>& q, LoopGeom& g) {
  int w = 0;
  for (std::size_t i = 0; i < g.curves.size(); ++i) {
    const Box& b = g.boxes[i];
    if (b.y0 > q.y || b.y1 <= q.y || b.x1 < q.x) continue;
    if (!g.trees[i]) g.trees[i] = sub_curve(g.curves[i]);
    const auto r = tree_crossings(*g.trees[i], q, 0);
    if (!r) return std::nullopt;
    w += *r;
  }
  return w;
}

}  // namespace

void union_filled_loops(Work& w) {
  if (w.loops.empty()) return;
  // Loops touched by a step that changes how contours meet (duplicates, crossings, zero angles).
  std::set<long> touched_curves;
  for (const Change& c : w.log)
    if (c.step == "duplicate" || c.step == "intersection" || c.step == "zero_angle") {
      touched_curves.insert(c.curve);
      if (c.other >= 0) touched_curves.insert(c.other);
    }
  std::vector<std::vector<OrientedPiece>> chains;
  std::vector<std::vector<HomogeneousCurve>> curves;
  std::vector<std::size_t> to_classify;
  std::set<std::size_t> seen;
  for (const InputLoop& L : w.loops) {
    std::vector<OrientedPiece> chain;
    bool touched = false;
    for (std::size_t c : L.curves) {
      const auto e = w.expand(c);
      chain.insert(chain.end(), e.begin(), e.end());
      touched = touched || touched_curves.count(long(c));
    }
    std::vector<HomogeneousCurve> hs;
    for (const auto& op : chain) hs.push_back(oriented(w, op));
    chains.push_back(chain);
    curves.push_back(std::move(hs));
    if (touched)
      for (const auto& op : chain)
        if (seen.insert(op.piece).second) to_classify.push_back(op.piece);
  }
  if (to_classify.empty()) return;
  const std::vector<std::size_t> live = w.live();
  // Control-point boxes of the live pieces (for side_points' local checks)
  // and of each loop: a closed chain inside a box that excludes q has
  // winding number 0 around q (each curve lies in its control hull, so the
  // chain is null-homotopic in the plane minus q), exactly, without
  // subdividing it.
  std::vector<Box> boxes;
  for (std::size_t j : live) boxes.push_back(box_of(euclidean_points(restricted(w.pieces[j].curve))));
  std::vector<DBox> dboxes;
  for (const Box& b : boxes) dboxes.push_back(dbox(b));
  std::vector<LoopGeom> geom(curves.size());
  for (std::size_t l = 0; l < curves.size(); ++l) {
    LoopGeom& g = geom[l];
    g.curves = curves[l];
    g.trees.resize(g.curves.size());
    for (const auto& h : curves[l]) {
      g.points.push_back(euclidean_points(h));
      const Box b = box_of(g.points.back());
      g.boxes.push_back(b);
      if (!g.box) g.box = b;
      else g.box = Box{std::min(g.box->x0, b.x0), std::min(g.box->y0, b.y0), std::max(g.box->x1, b.x1),
                       std::max(g.box->y1, b.y1)};
    }
  }
  auto outside = [](const Box& b, const Vec2<Rational>& q) { return q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1; };
  const std::size_t shapes = std::max<std::size_t>(1, w.shape_rules.size());
  // The shape seen at q: the last one (painted on top, SVG document order)
  // whose fill rule fills its winding there, -1 for none.
  auto top_shape = [&](const Vec2<Rational>& q, long& top) -> bool {
    std::vector<int> wn(shapes, 0);
    for (std::size_t l = 0; l < w.loops.size(); ++l) {
      if (curves[l].empty() || outside(*geom[l].box, q)) continue;
      const std::optional<int> r = loop_winding(q, geom[l]);
      if (!r) return false;
      wn[w.loops[l].shape] += *r;
    }
    top = -1;
    for (std::size_t s = 0; s < shapes; ++s)
      if (fills(s < w.shape_rules.size() ? w.shape_rules[s] : FillRule::nonzero, wn[s])) top = long(s);
    return true;
  };
  for (std::size_t k : to_classify) {
    Vec2<Rational> qp, qm;
    long tp = -1, tm = -1;
    if (!side_points(w, live, boxes, dboxes, k, qp, qm) || !top_shape(qp, tp) || !top_shape(qm, tm)) {
      w.note(w.change("union", "union_undecided", k,
                      "the windings on its two sides could not be certified (no clear side points within 2^-40 of "
                      "its size); role kept"));
      continue;
    }
    const bool any_p = tp >= 0, any_m = tm >= 0;
    Piece& p = w.pieces[k];
    if (tp == tm) {
      Change c = w.change("union", "union_dropped", k,
                          any_p ? (shapes == 1 ? "both sides are filled (fill rule): inside the filled region, not "
                                                 "part of its boundary; dropped"
                                               : "the same shape is seen on both sides (fill rules, later shapes "
                                                 "painted on top): not a visible edge; dropped")
                                : "neither side is filled (fill rule); dropped");
      c.displacement = 0.0;
      w.note(c);
      w.replace(k, {});
      continue;
    }
    const CurveRole role = any_p && any_m ? CurveRole::interface : CurveRole::boundary;
    if (p.curve.role != role) {
      w.note(w.change("union", "union_role", k,
                      std::string("role ") + to_string(p.curve.role) + " -> " + to_string(role) +
                          (role == CurveRole::boundary ? ": filled on exactly one side (fill rule)"
                                                       : ": filled on both sides, different shapes seen on the two")));
      // A role change keeps the geometry: the piece stays, with its new role.
      if (!p.changed) {
        InputCurve c = p.curve;
        c.role = role;
        const std::size_t np = w.add(std::move(c), p.source);
        w.pieces[np].curve.id = w.pieces[k].curve.id;
        w.replace(k, {{np, false}});
      } else {
        p.curve.role = role;
      }
    }
  }
}

}  // namespace bguard::clean
