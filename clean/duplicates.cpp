#include "clean/duplicates.hpp"

#include <algorithm>
#include <map>
#include <tuple>

#include "clean/curve_ops.hpp"

namespace bguard::clean {

namespace {

/// Euclidean points and weights scaled to w_0 = 1 of h elevated to `degree`.
std::pair<Poly<Rational>, std::vector<Rational>> normal_form(const HomogeneousCurve& h, std::size_t degree) {
  const HomogeneousCurve e = elevate_to(h, degree);
  std::vector<Rational> w;
  for (const auto& x : e.w) w.push_back(Rational(x / e.w.front()));
  return {euclidean_points(e), w};
}

}  // namespace

void merge_duplicates(Work& w) {
  // Candidates by their end points (unordered pair of the nearest doubles).
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, std::vector<std::size_t>> by_ends;
  const std::size_t n = w.pieces.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!w.pieces[k].alive) continue;
    const HomogeneousCurve h = restricted(w.pieces[k].curve);
    const Vec2<Rational> a = first_point(h), b = last_point(h);
    std::pair<double, double> da{to_double(a.x), to_double(a.y)}, db{to_double(b.x), to_double(b.y)};
    if (db < da) std::swap(da, db);
    auto& group = by_ends[{da, db}];
    bool merged = false;
    for (std::size_t j : group) {
      const HomogeneousCurve g = restricted(w.pieces[j].curve);
      const std::size_t deg = std::max(g.degree(), h.degree());
      const auto fg = normal_form(g, deg);
      for (int rev = 0; rev < 2 && !merged; ++rev) {
        const auto fh = normal_form(rev ? reversed(h) : h, deg);
        if (fh != fg) continue;
        Change c = w.change("duplicate", rev ? "reversed_duplicate_merged" : "duplicate_merged", k,
                            std::string(rev ? "the same curve traversed backwards as " : "the same curve as ") +
                                curve_label(w, j) + ": merged into it");
        c.other = w.pieces[j].source;
        c.other_id = w.set.curves[std::size_t(c.other)].id;
        c.displacement = 0.0;
        w.note(c);
        w.replace(k, {{j, rev != 0}});
        merged = true;
      }
      if (merged) break;
    }
    if (!merged) group.push_back(k);
  }
}

void merge_collinear_overlaps(Work& w) {
  struct Seg {
    std::size_t piece;
    Vec2<Rational> a, b;  // ends in the piece's direction
    Rational ua, ub;      // coordinates along the line
  };
  // Lines keyed exactly: normal (nx, ny) scaled so that its first non-zero
  // component is 1, and the offset c = n . p.
  std::map<std::tuple<Rational, Rational, Rational>, std::vector<Seg>> lines;
  const std::size_t n = w.pieces.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!w.pieces[k].alive) continue;
    const HomogeneousCurve h = restricted(w.pieces[k].curve);
    if (!is_straight_monotone(h)) continue;
    const Vec2<Rational> a = first_point(h), b = last_point(h);
    Vec2<Rational> nrm = perp(Vec2<Rational>(b - a));
    const Rational f = sgn(nrm.x) != 0 ? nrm.x : nrm.y;
    nrm = nrm / f;
    const Vec2<Rational> dir{nrm.y, Rational(-nrm.x)};  // a fixed direction of the line
    lines[{nrm.x, nrm.y, dot(nrm, a)}].push_back({k, a, b, dot(dir, a), dot(dir, b)});
  }
  for (auto& [key, segs] : lines) {
    if (segs.size() < 2) continue;
    // Components of segments whose extents overlap in more than a point.
    std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) {
      return std::min(x.ua, x.ub) < std::min(y.ua, y.ub);
    });
    std::size_t i = 0;
    while (i < segs.size()) {
      std::size_t j = i + 1;
      Rational reach = std::max(segs[i].ua, segs[i].ub);
      while (j < segs.size() && std::min(segs[j].ua, segs[j].ub) < reach) {
        reach = std::max(reach, std::max(segs[j].ua, segs[j].ub));
        ++j;
      }
      if (j - i >= 2) {
        // Breakpoints of the component and their exact points.
        std::map<Rational, Vec2<Rational>> points;
        for (std::size_t s = i; s < j; ++s) {
          points.emplace(segs[s].ua, segs[s].a);
          points.emplace(segs[s].ub, segs[s].b);
        }
        std::vector<Rational> us;
        for (const auto& [u, p] : points) us.push_back(u);
        // One new line per elementary interval, directed and named as its first covering segment.
        std::map<std::size_t, std::size_t> elementary;  // interval index -> new piece
        std::map<std::size_t, bool> elementary_forward;  // direction of the new piece (increasing u?)
        for (std::size_t s = i; s < j; ++s) {
          const Seg& g = segs[s];
          const Rational lo = std::min(g.ua, g.ub), hi = std::max(g.ua, g.ub);
          const bool fwd = g.ua < g.ub;
          std::vector<OrientedPiece> by;
          const std::size_t first = std::size_t(std::lower_bound(us.begin(), us.end(), lo) - us.begin());
          std::size_t parts = 0;
          for (std::size_t e = first; e + 1 < us.size() && us[e] < hi; ++e) {
            auto it = elementary.find(e);
            if (it == elementary.end()) {
              const Vec2<Rational>& p = points[us[e]];
              const Vec2<Rational>& q = points[us[e + 1]];
              const std::string id = w.pieces[g.piece].curve.id + "/" + std::to_string(++parts);
              const std::size_t np = w.add(fwd ? make_line(p, q, id, w.pieces[g.piece].curve.role)
                                               : make_line(q, p, id, w.pieces[g.piece].curve.role),
                                           w.pieces[g.piece].source);
              it = elementary.emplace(e, np).first;
              elementary_forward[e] = fwd;
            } else {
              ++parts;
            }
            by.push_back({it->second, elementary_forward[e] != fwd});
          }
          if (!fwd) std::reverse(by.begin(), by.end());
          Change c = w.change("duplicate", "collinear_overlap_merged", g.piece,
                              "straight and overlapping other straight curves on the same line: cut at their end "
                              "points into " + std::to_string(by.size()) + " segments, each kept once");
          c.displacement = 0.0;
          w.note(c);
          w.replace(g.piece, std::move(by));
        }
      }
      i = j;
    }
  }
}

}  // namespace bguard::clean
