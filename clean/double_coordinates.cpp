#include "clean/double_coordinates.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "clean/curve_ops.hpp"

namespace bguard::clean {

namespace {

/// How a point is written: the nearest double, the nearest point of a fine
/// dyadic grid (when doubles fail the check: short numbers for the exact
/// backend still), or exact.
enum Tier { as_double = 0, as_fine_dyadic = 1, as_exact = 2 };

struct Rounder {
  Rational grid;  ///< the fine grid's spacing: a power of two, 2^-64 of the input's size or less

  Rational round(const Rational& x, Tier t) const {
    if (t == as_exact) return x;
    if (t == as_double) {
      if (exact_double(x)) return x;  // most input coordinates (core's short-dyadic test, no conversion)
      const double d = nearest_double(x);
      return std::isfinite(d) ? rational_from_double(d) : x;
    }
    const Rational v = x / grid + Rational(1, 2);
    mpz_class n;
    mpz_fdiv_q(n.get_mpz_t(), v.get_num_mpz_t(), v.get_den_mpz_t());  // floor(x / grid + 1/2)
    return Rational(n) * grid;
  }
  Vec2<Rational> round(const Vec2<Rational>& q, Tier t) const { return {round(q.x, t), round(q.y, t)}; }
};

struct Rounded {
  InputCurve curve;
  double moved = 0;        ///< max |P' - P| over the control points, rounded up
  bool collapsed = false;  ///< every control point rounds to the same point: the piece is shorter than the grid
};

/// Piece p with its control points rounded at tier t, its end points at the
/// tier `ends` gives them (a shared end point is written the same way in every
/// piece); nullopt when nothing moves.
std::optional<Rounded> round_piece(const Piece& p, Tier t, const std::map<Vec2<Rational>, Tier>& ends,
                                   const Rounder& rd) {
  const HomogeneousCurve h = restricted(p.curve);
  InputCurve c = make_curve(h, p.curve.id, p.curve.role);
  Rational worst = 0;
  const std::size_t n = c.poles.size() - 1;
  for (std::size_t i = 0; i <= n; ++i) {
    Vec2<Rational>& q = c.poles[i];
    Tier ti = t;
    if (i == 0 || i == n) {
      auto it = ends.find(q);
      if (it != ends.end()) ti = std::max(ti, it->second);
    }
    const Vec2<Rational> r = rd.round(q, ti);
    const Vec2<Rational> d = r - q;
    worst = std::max(worst, Rational(dot(d, d)));
    q = r;
  }
  if (sgn(worst) == 0) return std::nullopt;
  const bool collapsed =
      std::all_of(c.poles.begin(), c.poles.end(), [&](const Vec2<Rational>& q) { return q == c.poles.front(); });
  return Rounded{std::move(c), sqrt_up(worst), collapsed};
}

}  // namespace

void round_coordinates_to_doubles(Work& w) {
  if (w.opt.coordinates != CoordinateMode::nearest_double) return;
  std::vector<std::size_t> live;
  const CurveSet base = w.current(&live);  // live does not change until the commit below
  Rounder rd;
  {
    int e = 0;
    std::frexp(w.size, &e);  // size < 2^e
    rd.grid = e - 64 >= 0 ? Rational(mpz_class(1) << (e - 64)) : Rational(1, mpz_class(1) << (64 - e));
  }
  std::map<std::size_t, Tier> tier;                  // pieces a violation named, and how they are written now
  std::map<Vec2<Rational>, Tier> ends;    // their end points, at their tier in every piece
  std::map<std::size_t, Rounded> rounded;
  std::map<std::size_t, std::string> why;
  constexpr int max_rounds = 8;
  bool ok = false;
  for (int round = 0; round < max_rounds && !ok; ++round) {
    rounded.clear();
    for (std::size_t k : live) {
      auto it = tier.find(k);
      if (auto r = round_piece(w.pieces[k], it == tier.end() ? as_double : it->second, ends, rd))
        rounded.emplace(k, std::move(*r));
    }
    if (rounded.empty()) {
      ok = true;  // nothing (left) to round: the set as it is passed certify()
      break;
    }
    // A piece that rounds to a point is left out: its two ends round to that
    // same point, so the pieces around it still meet there. If one of them is
    // blamed below, its end points move up a tier, and then this piece no
    // longer collapses in the next round, so it is back.
    CurveSet cand{base.source, base.format, base.domain, {}};
    std::vector<std::size_t> which;  // cand curve -> piece
    for (std::size_t i = 0; i < live.size(); ++i) {
      auto it = rounded.find(live[i]);
      if (it != rounded.end() && it->second.collapsed) continue;
      cand.curves.push_back(it != rounded.end() ? it->second.curve : base.curves[i]);
      which.push_back(live[i]);
    }
    const InputCheckResult chk = w.check(cand);
    if (chk.ok()) {
      ok = true;
      break;
    }
    bool blamed = false;
    std::set<std::size_t> raised;
    for (const Violation& v : chk.violations) {
      for (long c : {v.curve_a, v.curve_b}) {
        if (c < 0) continue;
        const std::size_t k = which[std::size_t(c)];
        if (!rounded.count(k) || !raised.insert(k).second) continue;
        Tier& t = tier.emplace(k, as_double).first->second;
        if (t == as_exact) continue;
        t = Tier(t + 1);
        blamed = true;
        why[k] = v.message;
        const HomogeneousCurve h = restricted(w.pieces[k].curve);
        for (const Vec2<Rational>& q : {first_point(h), last_point(h)}) {
          Tier& te = ends.emplace(q, as_double).first->second;
          te = std::max(te, t);
        }
      }
    }
    if (!blamed) break;  // the violations are not the rounding's: keep everything exact
  }
  if (!ok) {
    w.note(w.change("coordinates", "kept_exact", live.front(),
                    "no control point rounded: the rounded set still violated BG Sec. 3.1 after " +
                        std::to_string(max_rounds) + " rounds of writing the pieces at fault more finely"));
    return;
  }
  // One log entry per input curve: its pieces that moved, and the largest
  // move; one per dropped piece.
  std::map<long, std::pair<std::size_t, double>> per_source;  // source -> (pieces, worst)
  std::map<long, std::size_t> first_piece;
  std::map<std::size_t, double> moved;  // pieces written finely -> their move
  for (auto& [k, r] : rounded) {
    const long src = w.pieces[k].source;
    if (r.collapsed) {
      Change c = w.change("coordinates", "sub_ulp_piece_dropped", k,
                          "every control point rounds to the same double point: the piece is shorter than the "
                          "doubles' spacing there; dropped, the pieces at its ends meet at that point");
      c.displacement = r.moved;
      w.note(c);
      w.replace(k, {});
      continue;
    }
    if (auto it = tier.find(k); it != tier.end() && it->second != as_double) {
      moved[k] = r.moved;
    } else {
      auto& e = per_source[src];
      ++e.first;
      e.second = std::max(e.second, r.moved);
      first_piece.emplace(src, k);
    }
    const std::size_t np = w.add(std::move(r.curve), src);
    w.replace(k, {{np, false}});
  }
  for (const auto& [k, t] : tier) {
    if (t == as_double) continue;
    Change c = w.change("coordinates", t == as_exact ? "kept_exact" : "rounded_to_fine_grid", k,
                        std::string(t == as_exact ? "its control points stay exact rationals"
                                                  : "its control points are rounded to a grid of 2^-64 of the "
                                                    "input's size (11 bits finer than doubles), not to doubles") +
                            ": rounded to doubles, the set violates BG Sec. 3.1 (" + why[k] + ")");
    if (auto it = moved.find(k); it != moved.end()) c.displacement = it->second;
    w.note(c);
  }
  for (const auto& [src, e] : per_source) {
    Change c = w.change("coordinates", "rounded_to_double", first_piece[src],
                        std::to_string(e.first) + (e.first == 1 ? " piece" : " pieces") +
                            ": control points rounded to the nearest doubles (the exact BG Sec. 3.1 check passes on "
                            "the rounded set)");
    c.piece.clear();
    c.displacement = e.second;
    w.note(c);
  }
}

}  // namespace bguard::clean
