#include "clean/degenerate_curves.hpp"

#include <algorithm>

#include "clean/curve_ops.hpp"
#include "core/input_checks.hpp"

namespace bguard::clean {

namespace {

std::string param_text(const SingularParameter& p) {
  if (p.exact) return "t = " + rational_to_string(p.lo);
  return "t in (" + double_to_string(to_double(p.lo)) + ", " + double_to_string(to_double(p.hi)) + ")";
}

Rational pow2(int k) { return Rational(mpz_class(1), mpz_class(1) << k); }

}  // namespace

void drop_degenerate_curves(Work& w) {
  const std::size_t n = w.pieces.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!w.pieces[k].alive) continue;
    const HomogeneousCurve h = restricted(w.pieces[k].curve);
    if (!is_point(h)) continue;
    const Vec2<Rational> p = first_point(h);
    w.note(w.change("degenerate", "point_curve_dropped", k,
                    "all control points equal (" + double_to_string(to_double(p.x)) + ", " +
                        double_to_string(to_double(p.y)) + "): the curve is a point of length zero; dropped"));
    w.replace(k, {});
  }
}

void repair_irregular_curves(Work& w) {
  const std::size_t n = w.pieces.size();
  const Rational tol = w.tolerance(), tol2 = tol * tol;
  for (std::size_t k = 0; k < n; ++k) {
    if (!w.pieces[k].alive) continue;
    const InputCurve& in = w.pieces[k].curve;
    const std::vector<SingularParameter> params = singular_parameters(in);
    if (params.empty()) continue;
    std::string where;
    for (const auto& p : params) where += (where.empty() ? "" : ", ") + param_text(p);
    const HomogeneousCurve h = restricted(in);
    const std::string base = in.id;
    const CurveRole role = in.role;
    if (is_straight_monotone(h)) {
      const std::size_t line = w.add(make_line(first_point(h), last_point(h), base + "/line", role), w.pieces[k].source);
      Change c = w.change("irregular", "irregular_straightened", k,
                          "derivative vanishes at " + where +
                              "; its control points are collinear and monotone along the chord, so the trace is "
                              "exactly the segment between its ends: written as a line (same trace, new "
                              "parametrisation)");
      c.displacement = 0.0;
      w.note(c);
      w.replace(k, {{line, false}});
      continue;
    }
    // Chord intervals around each singular parameter.
    std::vector<std::pair<Rational, Rational>> cuts;
    Rational worst = 0;
    bool ok = true;
    for (const auto& p : params) {
      bool found = false;
      for (int e = 4; e <= 60 && !found; ++e) {
        const Rational s = pow2(e);
        const Rational a = std::max(Rational(0), Rational(p.lo - s)), b = std::min(Rational(1), Rational(p.hi + s));
        const HomogeneousCurve sub = restrict_to(h, a, b);
        if (first_point(sub) == last_point(sub)) continue;
        const Rational dev = squared_chord_deviation(sub);
        if (dev > tol2) continue;
        cuts.push_back({a, b});
        worst = std::max(worst, dev);
        found = true;
      }
      if (!found) ok = false;
    }
    if (!ok) {
      Change c = w.change("irregular", "irregular_rejected", k,
                          "derivative vanishes at " + where +
                              " and no chord over a parameter interval of length >= 2^-60 around it stays within "
                              "the tolerance; dropped");
      c.rejected = true;
      w.note(c);
      w.replace(k, {});
      continue;
    }
    // Merge overlapping intervals, then cut: sub-curves between the chords.
    std::sort(cuts.begin(), cuts.end());
    std::vector<std::pair<Rational, Rational>> merged;
    for (const auto& c : cuts) {
      if (!merged.empty() && c.first <= merged.back().second) merged.back().second = std::max(merged.back().second, c.second);
      else merged.push_back(c);
    }
    std::vector<OrientedPiece> by;
    Rational at = 0;
    int idx = 0;
    auto add = [&](InputCurve c) { by.push_back({w.add(std::move(c), w.pieces[k].source), false}); };
    for (const auto& [a, b] : merged) {
      if (a > at) add(make_curve(restrict_to(h, at, a), base + "/" + std::to_string(++idx), role));
      add(make_line(point_at(h, a), point_at(h, b), base + "/" + std::to_string(++idx), role));
      at = b;
    }
    if (at < 1) add(make_curve(restrict_to(h, at, Rational(1)), base + "/" + std::to_string(++idx), role));
    std::string spans;
    for (const auto& [a, b] : merged) spans += (spans.empty() ? "" : ", ") + ("[" + rational_to_string(a) + ", " + rational_to_string(b) + "]");
    Change c = w.change("irregular", "irregular_chord", k,
                        "derivative vanishes at " + where + ": the sub-curve over t in " + spans +
                            " replaced by its chord and the curve split there into " + std::to_string(by.size()) +
                            " regular pieces");
    c.displacement = sqrt_up(worst);
    w.note(c);
    w.replace(k, std::move(by));
  }
}

}  // namespace bguard::clean
