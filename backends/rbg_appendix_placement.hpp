// The two placements of RBG App. A ("Alternative Element Constructions"):
// `rbg-conepair` (individual cone pairs, Fig. 15) and `rbg-visibility`
// (visibility cones and trimmed segments). Both replace Sec. 3.3's choice of
// the tip and the second row; the rest of the element (Theorem 1's net and
// weights, the envelope) is the rbg construction's (construction_rbg.hpp).
//
// Everything happens on lines L(t) parallel to d. A point is written in the
// frame x = p_0 + s d + t n (d the chord direction, n its ccw normal: App. A
// is used when the piece is guardable with respect to the chord, line_frame()),
// so L(t) is {t = const} and every region bound becomes a linear function
// s = a + b t (a `Bound`): a closed half-plane cross(u, x - a) >= 0 is
// alpha + beta s + gamma t >= 0, a left bound if beta > 0, a right bound if
// beta < 0, a floor on t if beta = 0. gamma > 0 for every half-plane used
// here (n lies strictly inside every cone: all their directions are within
// 90 degrees of d), which is why segments grow with t and why moving a point
// by delta n (delta > 0) puts a point of a region's boundary strictly inside.
//
// Per i = 0 .. n-1 a region gives a segment [l_i(t), r_i(t)] on L(t):
//   conepair:   R_i = V1_i cap V2_i, the kernel segment k_i(t).
//   visibility: V1_i replaced by the visibility cone of the control segment
//               p_i p_{i+1} (visibility_halfplanes()), and the segments trimmed:
//               l_i = max_{j <= i} l_j, r_i = min_{j >= i} r_j (App. A).
// t_min: the lowest level where every segment is non-empty (the highest of
// the regions' lowest points m_i, App. A), and above every control point
// (below). For a base level b >= t_min, L is at t = b + delta with
// delta = mu w^2 / w_hat, and q_0, q_{n-1} are the points r_0(b), l_{n-1}(b) moved
// by delta n (the paper's shift "mu (w^2/w_hat) d-perp"), except at b = 0 (p_0's
// level, where t_min lies whenever the piece bulges away from the guarded
// side): there r_0(0) is p_0 itself, the apex of region 0, q_0 would land
// straight above p_0, the inner angle at p_0 would stay 90 degrees under
// bisection (Lemma 7 fails) and step (2) would bisect at sharp corners
// without end (1870 bisections instead of rbg's 14 on the RBG gear). So at
// b = 0, q_0 lies on L at half of min(r_0(delta), l_{n-1}(0)): strictly inside
// k_0, left of q_{n-1}, and at an inner angle that converges to 0 (both
// terms are O(w) while delta is O(w^2)). The same holds at p_n when
// l_{n-1}(0) is p_n itself, which the visibility cone of the last control
// segment gives (its bounding line is that segment's, through p_n): q_{n-1}
// then lies halfway from p_n's abscissa towards max(l_{n-1}(delta), q_0) (rbg-
// visibility needed 29853 step-2 bisections, then failed, on rational D_0069). The tip is where the lines p_0 q_0
// and p_n q_{n-1} meet; q_i <- 1/2 (max(q_{i-1}, l_i) + min(q_{n-1}, r_i)) at L's
// level (App. A).
// The candidates for b are t_min, the kinks of r_0 and l_{n-1} above t_min,
// and just below (by delta) each level where r_0 and l_{n-1} meet ("near
// t_max", Fig. 15 right); the valid candidate with the lowest tip wins (the
// paper's remark: the height-optimal t lies at one of them).
//
// Two conditions the paper leaves implicit are made explicit: L lies above
// every control point p_0 .. p_n (otherwise a first-row triangle
// (q_i, p_{i+1}, q_{i+1}) or a straight side is inverted; with d parallel to
// the chord, as in the paper's figures, the regions imply it), and a candidate
// is valid only if q_0 lies strictly left of q_{n-1} on L and the tip lies
// strictly beyond both on its sides.
//
// When k_0 and k_{n-1} already overlap at every candidate level (common: the
// side of a piece that bulges away from it, whose last region reaches below
// p_0, or an inflection where v+ = v_0 and v- = v_{n-1}), App. A's outer
// placement has no valid level; the lowest valid tip then has q_0 and q_{n-1}
// next to each other at a point X of every k_i, i.e. X in the common
// intersection of all cones, which is Sec. 3.3's placement. The caller
// (RbgConstruction::place) takes the lower of this placement and Sec. 3.3's
// (an admissible App. A placement too), Sec. 3.3's when there is no valid
// candidate or no second row (n = 1), and the pipeline counts per stage how
// often Sec. 3.3's won as "sec33_placements".
//
// Exact: every number is rational (lines, their crossings, midpoints).
// Float: the same formulas in doubles; the net is self-checked as for rbg.
#pragma once

#include <algorithm>
#include <concepts>
#include <map>
#include <optional>
#include <vector>

#include "backends/backend_concept.hpp"
#include "backends/exact_backend.hpp"
#include "backends/lazy_numbers.hpp"
#include "core/bezier.hpp"
#include "core/vec2.hpp"

namespace bguard::rbg {

/// What the placement needs of a number system: the Backend concept's
/// comparisons, predicates and norm (backend_concept.hpp), without curves.
/// ExactBackend and FloatBackend model it, and so does LazyNumbers
/// (lazy_numbers.hpp), with which place_appendix_filtered() runs it.
template <class K>
concept PlacementNumbers = requires(const typename K::FT& a, const Vec2<typename K::FT>& u) {
  typename K::FT;
  { K::compare(a, a) } -> std::same_as<int>;
  { K::sign_dot(u, u) } -> std::same_as<int>;
  { K::orientation(u, u, u) } -> std::same_as<int>;
  { K::norm(u) } -> std::same_as<typename K::FT>;
};

/// s = a + b t on L(t). `at` names up to two frame points on the bound's
/// line (control points 0 .. n, auxiliary points n+1 .. 2n+1; -1: none):
/// two bounds through a common point cross at that point's level, and the
/// trimmed segments keep a line through two control points once. Both
/// avoid ties (equal values from different expressions), which filtered
/// numbers can only decide in GMP numbers.
template <class FT>
struct Bound {
  FT a, b;
  int at[2] = {-1, -1};
};

/// The segment of a region on L(t): [max left(t), min right(t)], t >= floor.
/// No left (right) bound: unbounded on that side.
template <class FT>
struct Slab {
  std::vector<Bound<FT>> left, right;
  std::optional<FT> floor;
};

/// The frame x = p0 + s d + t n of one side.
template <PlacementNumbers B>
struct LineFrame {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  V p0, d, n;
  FT det;  ///< cross(d, n) > 0

  FT s_of(const V& x) const { return cross(x - p0, n) / det; }
  FT t_of(const V& x) const { return cross(d, x - p0) / det; }
  V point(const FT& s, const FT& t) const { return p0 + s * d + t * n; }
};

/// A half-plane direction u in the frame: beta = cross(u, d), gamma =
/// cross(u, n) and the bounds' common slope -gamma / beta, computed once per
/// direction, so that bounds of parallel half-planes share one slope number
/// (equal slopes are then decided without GMP numbers by filtered numbers).
template <PlacementNumbers B>
struct Direction {
  using FT = typename B::FT;
  Vec2<FT> u;
  FT beta, gamma, slope;
  int sign_beta = 0;
  bool valid = false;  ///< gamma > 0 (header)

  Direction(const LineFrame<B>& fr, const Vec2<FT>& dir) : u(dir), beta(cross(dir, fr.d)), gamma(cross(dir, fr.n)) {
    valid = B::compare(gamma, FT(0)) > 0;
    sign_beta = B::compare(beta, FT(0));
    if (valid && sign_beta != 0) slope = FT(-gamma) / beta;
  }
};

/// Adds the half-plane cross(u, x - a) >= 0 to a slab; false if it is not
/// of the kind described in the header (gamma <= 0: not produced by
/// guardable pieces, except through rounding).
template <PlacementNumbers B>
bool add_halfplane(Slab<typename B::FT>& sl, const LineFrame<B>& fr, const Direction<B>& dir,
                   const Vec2<typename B::FT>& a, int at0 = -1, int at1 = -1) {
  using FT = typename B::FT;
  if (!dir.valid) return false;
  const FT alpha = cross(dir.u, fr.p0 - a);
  if (dir.sign_beta == 0) {
    const FT f = FT(-alpha) / dir.gamma;
    if (!sl.floor || B::compare(f, *sl.floor) > 0) sl.floor = f;
    return true;
  }
  // s = -(alpha + gamma t) / beta
  (dir.sign_beta > 0 ? sl.left : sl.right).push_back(Bound<FT>{FT(-alpha) / dir.beta, dir.slope, {at0, at1}});
  return true;
}


template <class FT>
FT eval(const Bound<FT>& b, const FT& t) {
  return b.a + b.b * t;
}

/// max (want_max) or min of the bounds at t; nullopt if there are none.
template <PlacementNumbers B>
std::optional<typename B::FT> extreme_at(const std::vector<Bound<typename B::FT>>& bs, const typename B::FT& t,
                                         bool want_max) {
  std::optional<typename B::FT> r;
  for (const auto& b : bs) {
    const auto v = eval(b, t);
    if (!r || B::compare(v, *r) * (want_max ? 1 : -1) > 0) r = v;
  }
  return r;
}

/// The lowest level with a segment of non-empty interior above it: the
/// largest of the floor and, per (left, right) pair, the level where they
/// cross. nullopt when the slab is empty or of zero width at every level;
/// an engaged optional holding nullopt when nothing bounds it from below.
/// `point_levels` (optional): the levels t of the frame points (Bound::at);
/// two bounds whose lines pass through the same frame point cross at that
/// point's level, which is then taken as that number itself (the same value:
/// filtered numbers then see the equal levels of a shared point as one
/// number instead of a tie to evaluate in GMP numbers).
template <PlacementNumbers B>
std::optional<std::optional<typename B::FT>> lowest_level(const Slab<typename B::FT>& sl,
                                                         const std::vector<typename B::FT>* point_levels = nullptr) {
  using FT = typename B::FT;
  auto shared_point = [&](const Bound<FT>& x, const Bound<FT>& y) -> int {
    if (!point_levels) return -1;
    for (int u : x.at)
      if (u >= 0 && (u == y.at[0] || u == y.at[1])) return u;
    return -1;
  };
  std::optional<FT> lo = sl.floor;
  for (const auto& l : sl.left)
    for (const auto& r : sl.right) {
      // l.a + l.b t <= r.a + r.b t  <=>  (l.b - r.b) t <= r.a - l.a
      // (signs by comparing, not by subtracting: equal slopes are one number)
      const int sd = B::compare(l.b, r.b);
      if (sd > 0) return std::nullopt;  // bounded above: not a region of a guardable piece
      if (sd == 0) {
        if (B::compare(r.a, l.a) <= 0) return std::nullopt;  // never of positive width
        continue;
      }
      const int k = shared_point(l, r);
      const FT t = k >= 0 ? (*point_levels)[std::size_t(k)] : FT(FT(r.a - l.a) / FT(l.b - r.b));
      if (!lo || B::compare(t, *lo) > 0) lo = t;
    }
  return lo;
}

/// The pieces of the upper (want_max) or lower envelope of bounds on
/// [t0, inf): the start level of every piece after the first (its kinks),
/// and the bound of every piece.
template <PlacementNumbers B>
void envelope(const std::vector<Bound<typename B::FT>>& bs, const typename B::FT& t0, bool want_max,
              std::vector<typename B::FT>& kinks, std::vector<Bound<typename B::FT>>& pieces) {
  using FT = typename B::FT;
  if (bs.empty()) return;
  const int sg = want_max ? 1 : -1;
  // The bound that is extreme at t0, ties to the one that stays extreme.
  std::size_t cur = 0;
  for (std::size_t k = 1; k < bs.size(); ++k) {
    const int c = B::compare(eval(bs[k], t0), eval(bs[cur], t0)) * sg;
    if (c > 0 || (c == 0 && B::compare(bs[k].b, bs[cur].b) * sg > 0)) cur = k;
  }
  pieces.push_back(bs[cur]);
  FT at = t0;
  for (std::size_t guard = 0; guard < bs.size(); ++guard) {
    std::optional<FT> next_t;
    std::size_t next = cur;
    for (std::size_t k = 0; k < bs.size(); ++k) {
      if (B::compare(bs[k].b, bs[cur].b) * sg <= 0) continue;  // never overtakes
      const FT x = (bs[cur].a - bs[k].a) / (bs[k].b - bs[cur].b);
      if (B::compare(x, at) <= 0) continue;
      const int c = next_t ? B::compare(x, *next_t) : -1;
      if (c < 0 || (c == 0 && B::compare(bs[k].b, bs[next].b) * sg > 0)) next_t = x, next = k;
    }
    if (!next_t) break;
    kinks.push_back(*next_t);
    pieces.push_back(bs[next]);
    at = *next_t;
    cur = next;
  }
}

/// The visibility cone of the control segment p_i p_{i+1} (App. A), as
/// half-planes: points r with (p_i, p_{i+1}, r) positively oriented and the
/// triangle's interior free of the control polygon. The polygon of a
/// guardable side is monotone in d, so its part before p_i (after p_{i+1})
/// can only enter the triangle across the side r p_i (p_{i+1} r); a vertex p_j
/// right of the line p_i p_{i+1} cannot be inside, and the polygon's pieces
/// left of that line stay out of the triangle when r is left of the line
/// from p_j through p_i (j < i) and from p_{i+1} to p_j (j > i+1), for every
/// such p_j left of the line p_i p_{i+1} (each piece then lies in the closed
/// half-plane beyond that triangle side). This cone, bounded by lines
/// through p_i and p_{i+1} as the paper's (its bounds on L(t) are linear), is
/// sound and contains V1_i (whose points lie left of every control vector at
/// p_i, and the p_j - p_{i+1} are sums of control vectors turning left of v_i);
/// it misses the points that see the segment past a vertex beyond r, which
/// a region with linear bounds cannot include in general
/// (tests/backends/test_rbg_appendix.cpp checks both directions).
/// Each half-plane is cross(first, x - second) >= 0.
/// visibility_lines() gives each half-plane as its directed boundary line
/// (from, to) through two control points, the half-plane on its left.
template <PlacementNumbers B>
std::vector<std::pair<std::size_t, std::size_t>> visibility_lines(const Poly<typename B::FT>& p, std::size_t i) {
  std::vector<std::pair<std::size_t, std::size_t>> ls;
  ls.push_back({i, i + 1});
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j == i || j == i + 1) continue;
    if (B::orientation(p[i], p[i + 1], p[j]) <= 0) continue;
    if (j < i) ls.push_back({j, i});
    else ls.push_back({i + 1, j});
  }
  return ls;
}
template <PlacementNumbers B>
std::vector<std::pair<Vec2<typename B::FT>, Vec2<typename B::FT>>> visibility_halfplanes(const Poly<typename B::FT>& p,
                                                                                         std::size_t i) {
  std::vector<std::pair<Vec2<typename B::FT>, Vec2<typename B::FT>>> hs;
  for (const auto& [from, to] : visibility_lines<B>(p, i)) hs.push_back({p[to] - p[from], p[from]});
  return hs;
}

/// The tip and second row of one side.
template <PlacementNumbers B>
struct SecondRow {
  Vec2<typename B::FT> tip;
  std::vector<Vec2<typename B::FT>> q;
  Vec2<typename B::FT> d;  ///< the rows' direction (L's)
};

/// The direction of the lines L: the chord's (1-norm unit), when the piece
/// is guardable with respect to it (RBG Def. 5: every control and auxiliary
/// control vector has a positive component along it); else nullopt and the
/// caller uses Sec. 3.3. The chord is a positive sum of the control vectors
/// and of the auxiliary ones (w_0 = w_n = 1), so it lies inside both vector
/// cones, as Theorem 1's definition of v+, v- relative to d presumes, and p_n
/// lies on L(0) like p_0, as in the paper's figures. (With the side frame's
/// axis instead, which can lie outside the cone of the control vectors,
/// 3 of 100 rational A instances got an element the verifier certifies
/// irregular although its net passed the Theorem 1 self-check; see
/// docs/design.md.)
///
/// Without `unit_d` the frame's d is the chord itself (not divided by its
/// 1-norm): the lines L(t), their order and every point built on them are the
/// same, with t and s scaled by 1/|c|_1 (so the caller passes delta in those
/// units: mu w^2/w_hat / w = mu w / w_hat). For exact numbers this keeps the
/// normalisation's long quotient out of every bound, crossing and point
/// (filtered numbers evaluate ties and results exactly: shorter numbers,
/// the same rationals).
template <PlacementNumbers B, class Frame>
std::optional<LineFrame<B>> line_frame(const Frame& f, bool unit_d = true) {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  const V c = f.p.back() - f.p.front();
  for (const Poly<FT>* pts : {&f.p, &f.aux})
    for (std::size_t i = 0; i + 1 < pts->size(); ++i)
      if (B::sign_dot(c, (*pts)[i + 1] - (*pts)[i]) <= 0) return std::nullopt;
  const V d = unit_d ? V(c / B::norm(c)) : c;
  return LineFrame<B>{f.p.front(), d, perp(d), cross(d, perp(d))};
}

/// The App. A placement (header comment) for one side, or nullopt when no
/// candidate is valid (the caller falls back to Sec. 3.3). `Frame` is the
/// rbg side frame (construction_rbg.hpp: p, aux, vp, vm, avp, avm, axis).
/// Without `unit_d` (line_frame()), delta is in the chord frame's units
/// (delta / w) and the result's d is the chord: the same tip and q.
template <PlacementNumbers B, class Frame>
std::optional<SecondRow<B>> place_appendix(const Frame& f, const typename B::FT& delta, bool visibility,
                                           bool unit_d = true) {
  using FT = typename B::FT;
  using V = Vec2<FT>;
  const std::size_t n = f.p.size() - 1;
  if (n < 2) return std::nullopt;
  const auto frame = line_frame<B>(f, unit_d);
  if (!frame || B::compare(frame->det, FT(0)) <= 0) return std::nullopt;
  const LineFrame<B>& fr = *frame;


  // The regions' slabs, i = 0 .. n-1; one Direction per direction.
  const Direction<B> dvp(fr, f.vp), dvm(fr, f.vm), davp(fr, f.avp), davm(fr, f.avm);
  std::map<std::size_t, Direction<B>> line_dir;  // by line key from * (n + 1) + to
  std::vector<Slab<FT>> own(n);
  for (std::size_t i = 0; i < n; ++i) {
    Slab<FT>& sl = own[i];
    if (visibility) {
      for (const auto& [from, to] : visibility_lines<B>(f.p, i)) {
        const std::size_t key = from * (n + 1) + to;
        auto it = line_dir.find(key);
        if (it == line_dir.end()) it = line_dir.emplace(key, Direction<B>(fr, f.p[to] - f.p[from])).first;
        if (!add_halfplane<B>(sl, fr, it->second, f.p[from], int(from), int(to))) return std::nullopt;
      }
    } else {
      if (!add_halfplane<B>(sl, fr, dvp, f.p[i], int(i)) || !add_halfplane<B>(sl, fr, dvm, f.p[i], int(i)))
        return std::nullopt;
    }
    const int aux_id = int(n + 1 + i);
    if (!add_halfplane<B>(sl, fr, davp, f.aux[i], aux_id) || !add_halfplane<B>(sl, fr, davm, f.aux[i], aux_id))
      return std::nullopt;
  }
  std::vector<Slab<FT>> seg = own;
  if (visibility) {  // trimmed segments: left bounds of j <= i, right bounds of j >= i (each line once)
    auto append = [](std::vector<Bound<FT>>& to, const std::vector<Bound<FT>>& from) {
      for (const auto& b : from) {
        // a line through two control points is the same bound in every region
        const bool repeated = b.at[0] >= 0 && b.at[1] >= 0 && std::any_of(to.begin(), to.end(), [&](const Bound<FT>& x) {
          return x.at[0] == b.at[0] && x.at[1] == b.at[1];
        });
        if (!repeated) to.push_back(b);
      }
    };
    for (std::size_t i = 1; i < n; ++i) append(seg[i].left, seg[i - 1].left);
    for (std::size_t i = n - 1; i-- > 0;) append(seg[i].right, seg[i + 1].right);
  }

  // t_min: every segment non-empty, L above every control point.
  std::vector<FT> levels;  // t of the frame points: p_0 .. p_n, then the auxiliary points
  for (const auto& x : f.p) levels.push_back(fr.t_of(x));
  FT t_min = levels.front();  // 0
  for (const FT& t : levels)
    if (B::compare(t, t_min) > 0) t_min = t;
  for (std::size_t i = 0; i < n; ++i) levels.push_back(fr.t_of(f.aux[i]));
  for (const auto& sl : seg) {
    const auto lo = lowest_level<B>(sl, &levels);
    if (!lo) return std::nullopt;
    if (*lo && B::compare(**lo, t_min) > 0) t_min = **lo;
  }
  const auto& right0 = seg.front().right;
  const auto& left1 = seg.back().left;
  if (right0.empty() || left1.empty()) return std::nullopt;

  // Candidate base levels.
  std::vector<FT> cand{t_min};
  std::vector<Bound<FT>> pieces0, pieces1;
  envelope<B>(right0, t_min, false, cand, pieces0);
  envelope<B>(left1, t_min, true, cand, pieces1);
  for (const auto& a : pieces0)
    for (const auto& b : pieces1) {
      if (B::compare(a.b, b.b) == 0) continue;
      const FT x = (b.a - a.a) / (a.b - b.b) - delta;  // just below where r_0 meets l_{n-1}
      if (B::compare(x, t_min) > 0) cand.push_back(x);
    }

  const V pn = f.p.back();
  const FT sn = fr.s_of(pn), tn = fr.t_of(pn);
  std::optional<SecondRow<B>> best;
  FT best_level(0);
  std::vector<FT> s(n);
  for (const FT& b : cand) {
    const FT tl = b + delta;
    FT s1 = *extreme_at<B>(left1, b, true);
    FT s0 = *extreme_at<B>(right0, b, false);
    // At p_0's own level r_0 is p_0 (the apex of region 0): q_0 moves along
    // L towards the right end of k_0 instead (header). Likewise q_{n-1} when
    // l_{n-1} passes through p_n (a visibility cone's control-segment line
    // does), towards the left end of k_{n-1}.
    if (B::compare(b, FT(0)) == 0) {
      const FT s1_base = s1;
      if (B::compare(s0, FT(0)) == 0) {
        s0 = *extreme_at<B>(right0, tl, false);
        if (B::compare(s1_base, s0) < 0) s0 = s1_base;
        s0 = s0 / FT(2);
      }
      if (B::compare(tn, FT(0)) == 0 && B::compare(s1_base, sn) == 0) {
        FT gap = sn - *extreme_at<B>(left1, tl, true);
        if (B::compare(sn - s0, gap) < 0) gap = sn - s0;
        s1 = sn - gap / FT(2);
      }
    }
    if (B::compare(s0, s1) >= 0) continue;
    // Tip: lambda (s0, tl) = (sn, tn) + mu (s1 - sn, tl - tn), lambda, mu > 1.
    const FT det = (s1 - sn) * tl - s0 * (tl - tn);
    if (B::compare(det, FT(0)) == 0) continue;
    const FT lambda = ((s1 - sn) * tn - sn * (tl - tn)) / det;
    const FT mu = (s0 * tn - tl * sn) / det;
    if (B::compare(lambda, FT(1)) <= 0 || B::compare(mu, FT(1)) <= 0) continue;
    const FT level = lambda * tl;
    if (best && B::compare(level, best_level) >= 0) continue;
    // The second row between them (App. A's assignment).
    s[0] = s0;
    s[n - 1] = s1;
    bool ok = true;
    for (std::size_t i = 1; i + 1 < n && ok; ++i) {
      FT lo = s[i - 1], hi = s1;
      if (const auto l = extreme_at<B>(seg[i].left, tl, true); l && B::compare(*l, lo) > 0) lo = *l;
      if (const auto r = extreme_at<B>(seg[i].right, tl, false); r && B::compare(*r, hi) < 0) hi = *r;
      if (B::compare(lo, hi) >= 0) ok = false;
      else s[i] = (lo + hi) / FT(2);
    }
    if (!ok) continue;
    SecondRow<B> row;
    row.q.resize(n);
    for (std::size_t i = 0; i < n; ++i) row.q[i] = fr.point(s[i], tl);
    row.tip = f.p.front() + lambda * (row.q[0] - f.p.front());
    row.d = fr.d;
    best = std::move(row);
    best_level = level;
  }
  return best;
}

/// A copy of a side frame's inputs to place_appendix() in other numbers.
template <class FT>
struct FrameCopy {
  Poly<FT> p, aux;
  Vec2<FT> vp, vm, avp, avm;
  struct {
    Vec2<FT> d, n;
  } axis;
};
using ExactFrame = FrameCopy<ExactBackend::FT>;

template <class To, class Frame, class Conv>
FrameCopy<To> copy_frame(const Frame& f, Conv conv) {
  FrameCopy<To> e;
  for (const auto& x : f.p) e.p.push_back(conv(x));
  for (const auto& x : f.aux) e.aux.push_back(conv(x));
  e.vp = conv(f.vp), e.vm = conv(f.vm), e.avp = conv(f.avp), e.avm = conv(f.avm);
  e.axis.d = conv(f.axis.d), e.axis.n = conv(f.axis.n);
  return e;
}

/// place_appendix() for a backend that rounds: computed exactly from the
/// frame's numbers, then rounded to B (as tip_base_of() does for
/// Sec. 3.3). In doubles the kernel bounds, their crossings and the tip
/// accumulate errors that push q_i onto or past the cones' boundaries (the
/// self-check then fails: 14-75 % of the float runs on polynomial A-D);
/// exactly, every q_i is inside by a margin of order delta, which one
/// rounding of the result keeps.
template <Backend B, class Frame>
std::optional<SecondRow<B>> place_appendix_exactly(const Frame& f, const typename B::FT& delta, bool visibility) {
  using V = Vec2<typename B::FT>;
  using Q = ExactBackend::FT;
  auto back = [](const Vec2<Q>& v) { return V{B::from_rational(v.x.rational()), B::from_rational(v.y.rational())}; };
  const auto e = copy_frame<Q>(f, [](const V& v) { return Vec2<Q>{Q(B::to_rational(v.x)), Q(B::to_rational(v.y))}; });
  const auto row = place_appendix<ExactBackend>(e, Q(B::to_rational(delta)), visibility);
  if (!row) return std::nullopt;
  SecondRow<B> r;
  r.tip = back(row->tip);
  r.d = back(row->d);
  for (const auto& q : row->q) r.q.push_back(back(q));
  return r;
}

/// place_appendix() on the frame's exact values with filtered numbers
/// (LazyNumbers): every decision is the exact one (so the same candidate
/// wins as in place_appendix_exactly()), but only ties are evaluated in GMP
/// numbers. The result: for ExactBackend the exact placement (the same
/// rationals as place_appendix<ExactBackend>(): same formulas), for a
/// rounding backend doubles within the intervals of the exact placement,
/// which the caller certifies (Theorem 1's premise on the net) before use
/// and replaces by place_appendix_exactly()'s where that fails.
///
/// For ExactBackend the placement runs in the chord frame without
/// normalisation (line_frame(), `unit_d`), with delta / w for delta (w the
/// chord's 1-norm): the same rationals for the tip and q, built from shorter
/// numbers (a third of rbg-conepair/exact's instructions on rational D were
/// exact evaluations of placements and of their nets' line intersections
/// with the normalised d); the rows' direction d is then the chord, which
/// the net uses only as a direction (Theorem 1: rows parallel to d). A
/// rounding backend keeps the normalised frame (its doubles unchanged).
template <Backend B, class Frame>
std::optional<SecondRow<LazyNumbers>> place_appendix_lazy(const Frame& f, const typename B::FT& delta, bool visibility,
                                                         const typename B::FT* delta_per_w = nullptr) {
  using V = Vec2<typename B::FT>;
  // Not first in plain intervals (as Sec. 3.3's tip base is, tip_base_of()):
  // measured on rational C/D (issue 9, session 9), App. A's interval pass
  // took 37 % fewer instructions but 5-10 % more wall time than the lazy
  // numbers alone on rbg-conepair/float and rbg-visibility/float, and
  // without it steps 1-2 were 4-8 % faster than before the pass existed
  // (interleaved pinned runs); docs/design.md "Plain intervals before lazy numbers".
  using L = LazyNumbers;
  const auto e = copy_frame<L::FT>(f, [](const V& v) { return L::of(v); });
  const bool unit_d = !std::is_same_v<B, ExactBackend> || !delta_per_w;
  return place_appendix<L>(e, L::of(unit_d ? delta : *delta_per_w), visibility, unit_d);
}

/// A lazy placement in B's numbers: exact values (each number's DAG
/// evaluated once) or doubles within the intervals (LazyNumbers::approx).
template <Backend B>
SecondRow<B> placement_in(const SecondRow<LazyNumbers>& row) {
  using L = LazyNumbers;
  using V = Vec2<typename B::FT>;
  auto back = [](const Vec2<L::FT>& v) {
    if constexpr (std::is_same_v<B, ExactBackend>) return V{L::exact(v.x), L::exact(v.y)};
    else return V{L::approx(v.x), L::approx(v.y)};
  };
  SecondRow<B> r;
  r.tip = back(row.tip);
  r.d = back(row.d);
  for (const auto& q : row.q) r.q.push_back(back(q));
  return r;
}

/// place_appendix_lazy() in B's numbers.
template <Backend B, class Frame>
std::optional<SecondRow<B>> place_appendix_filtered(const Frame& f, const typename B::FT& delta, bool visibility,
                                                    const typename B::FT* delta_per_w = nullptr) {
  const auto row = place_appendix_lazy<B>(f, delta, visibility, delta_per_w);
  if (!row) return std::nullopt;
  return placement_in<B>(*row);
}

}  // namespace bguard::rbg
