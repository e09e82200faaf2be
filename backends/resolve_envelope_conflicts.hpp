// Step (2) of BG Sec. 3.4 / RBG Sec. 4: while two envelopes intersect except
// at the curves' shared endpoints, bisect the curve with the larger envelope
// height (Remark "envelope size"; RBG: the tallest element). Terminates by
// BG Prop. 3.8 (RBG Lemma 7). Envelopes come from the construction.
//
// Candidate pairs come from an R-tree over the envelopes' outward-rounded
// bounding boxes (the paper uses an interval tree, Sec. 5.5), never from an
// all-pairs loop. Every piece is checked once against every piece alive when
// it is dequeued; pieces created later check themselves against it, so when
// the queue is empty no conflicting pair remains.
#pragma once

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "backends/bisect_until_guardable.hpp"
#include "backends/construction.hpp"
#include "core/memory_budget.hpp"
#include "backends/pipeline_types.hpp"

namespace bguard {

/// Whether bisection can still shrink the envelope of `p` in B's numbers
/// (B::resolves). The magnitude that matters is that of n.p, the coordinate
/// along the envelope's normal, per axis: a corner at the origin has tiny y
/// but not tiny x coordinates.
template <Backend B>
bool above_resolution(const Piece<B>& p) {
  const Box2& b = p.box;
  const auto nx = B::to_interval(p.normal.x), ny = B::to_interval(p.normal.y);
  const double mag = std::max(std::fabs(nx.first), std::fabs(nx.second)) * std::max(std::fabs(b.xmin), std::fabs(b.xmax)) +
                     std::max(std::fabs(ny.first), std::fabs(ny.second)) * std::max(std::fabs(b.ymin), std::fabs(b.ymax));
  return B::resolves(B::to_interval(p.height).second, mag);
}

/// In: guarded pieces (make_guarded done). Out: the conflict-free set, sorted
/// by (curve, parameter). Returns "" or the reason of a failure.
/// Counters go to `stage` ("bisections", "envelope_tests",
/// "envelope_exact_tests"); the deepest piece to max_depth.
template <Backend B, class C>
std::string resolve_envelope_conflicts(std::vector<Piece<B>>& pieces, const ConstructionContext<B>& ctx,
                                       const PipelineOptions& opt, StageStats& stage, int& max_depth) {
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  using Entry = std::pair<BBox, std::size_t>;
  auto to_box = [](const Box2& b) { return BBox(BPoint(b.xmin, b.ymin), BPoint(b.xmax, b.ymax)); };

  std::vector<char> alive(pieces.size(), 1);
  std::vector<Entry> entries;
  entries.reserve(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) entries.emplace_back(to_box(pieces[i].box), i);
  bgi::rtree<Entry, bgi::rstar<16>> tree(entries.begin(), entries.end());
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < pieces.size(); ++i) queue.push_back(i);
  std::vector<Entry> hits;
  std::size_t& n_bisections = stage.count("bisections");
  std::size_t& n_tests = stage.count("envelope_tests");
  std::size_t& n_exact = stage.count("envelope_exact_tests");

  MemoryBudget memory(opt.max_memory);
  auto bisect_at = [&](std::size_t k) -> std::string {
    if (memory.exceeded()) return memory.reason();
    if (pieces[k].depth >= opt.max_depth)
      return "curve " + std::to_string(pieces[k].curve) + ": envelope conflicts not resolved after " +
             std::to_string(pieces[k].depth) + " bisections (budget max_depth)";
    if (pieces.size() + 2 > opt.max_pieces) return "more than max_pieces curve pieces needed";
    tree.remove(Entry(to_box(pieces[k].box), k));
    alive[k] = 0;
    auto [a, b] = bisect_piece(pieces[k]);
    ++n_bisections;
    // BG Lemma 3.6 / RBG Lemma 3 keep a guardable curve's halves guardable
    // for a fixed point o; RBG's o is each piece's own chord midpoint (Sec. 5),
    // so a half can lose guardability: it is bisected on as in step (1)
    // (RBG Lemma 2: it converges), counted as step (2) bisections.
    std::vector<Piece<B>> children;
    for (Piece<B>* child : {&a, &b}) {
      if (C::guardable(*child, ctx)) {
        children.push_back(std::move(*child));
        continue;
      }
      std::size_t more = 0;
      if (std::string err = bisect_until_guardable<B, C>(*child, ctx, opt, children, more); !err.empty())
        return "curve " + std::to_string(child->curve) + ": " + err;
      n_bisections += more;
    }
    for (Piece<B>& child : children) {
      std::string measured;
      ConstructionContext<B> cctx = ctx;
      cctx.failure = &measured;
      if (!C::make_guarded(child, cctx))
        return "curve " + std::to_string(child.curve) + ": the guard construction on the sub-curve [" +
               rational_to_string(child.s0) + ", " + rational_to_string(child.s1) + "] degenerated: " +
               (measured.empty() ? std::string("the element placement is empty") : measured);
    }
    for (Piece<B>& child : children) {
      const std::size_t id = pieces.size();
      max_depth = std::max(max_depth, child.depth);
      pieces.push_back(std::move(child));
      alive.push_back(1);
      tree.insert(Entry(to_box(pieces[id].box), id));
      queue.push_back(id);
    }
    return "";
  };

  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    if (!alive[i]) continue;
    hits.clear();
    tree.query(bgi::intersects(to_box(pieces[i].box)), std::back_inserter(hits));
    std::sort(hits.begin(), hits.end(), [](const Entry& a, const Entry& b) { return a.second < b.second; });
    for (const Entry& h : hits) {
      const std::size_t j = h.second;
      if (j == i || !alive[j]) continue;
      ++n_tests;
      if (certainly_separated(pieces[i].envelope_iv, pieces[j].envelope_iv)) continue;
      ++n_exact;
      if (!envelopes_conflict<B>(pieces[i].envelope, pieces[j].envelope)) continue;
      // Bisect the one with the larger envelope height; on a tie, the piece under test.
      const bool bisect_j = B::compare(pieces[j].height, pieces[i].height) > 0;
      // A backend that rounds its constructions cannot separate envelopes
      // below its resolution (curves that rounding brought within a few
      // ulps): fail now, naming both curves, instead of bisecting on.
      if (const Piece<B>& big = pieces[bisect_j ? j : i]; !above_resolution(big)) {
        // What was measured: the two pieces, whether they share an end
        // point, where, and the height that is below the resolution.
        const Box2& b = big.box;
        auto piece = [](const Piece<B>& q) {
          return "curve " + std::to_string(q.curve) + " on [" + rational_to_string(q.s0) + ", " +
                 rational_to_string(q.s1) + "]";
        };
        const Piece<B>& a = pieces[i];
        const Piece<B>& c = pieces[j];
        const bool share = a.c.front() == c.c.front() || a.c.front() == c.c.back() || a.c.back() == c.c.front() ||
                           a.c.back() == c.c.back();
        return "the envelopes of " + piece(a) + " and " + piece(c) + (share ? " (which share an end point)" : "") +
               " overlap near (" + double_to_string((b.xmin + b.xmax) / 2) + ", " +
               double_to_string((b.ymin + b.ymax) / 2) + "), and the taller one's height " +
               double_to_string(B::to_interval(big.height).second) + " is below the " + B::name +
               " backend's resolution at those coordinates (2^-46 of their size along its normal): bisection "
               "cannot separate them";
      }
      if (std::string err = bisect_at(bisect_j ? j : i); !err.empty()) return err;
      if (!bisect_j) break;  // i is gone; its children are queued
    }
  }
  std::vector<Piece<B>> out;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (alive[i]) out.push_back(std::move(pieces[i]));
  std::sort(out.begin(), out.end(), [](const Piece<B>& a, const Piece<B>& b) {
    return a.curve != b.curve ? a.curve < b.curve : a.s0 < b.s0;
  });
  pieces = std::move(out);
  return "";
}

}  // namespace bguard
