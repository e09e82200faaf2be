#include "clean/zero_angles.hpp"

#include <algorithm>
#include <map>

#include "clean/curve_ops.hpp"
#include "core/input_checks.hpp"

namespace bguard::clean {

namespace {

Rational pow2(int k) { return Rational(mpz_class(1), mpz_class(1) << k); }

/// Direction leaving end e (first control point different from the end).
Vec2<Rational> outgoing(const HomogeneousCurve& h, int e) {
  const Poly<Rational> p = euclidean_points(h);
  const std::size_t n = p.size() - 1;
  const Vec2<Rational>& o = e == 0 ? p[0] : p[n];
  for (std::size_t k = 1; k <= n; ++k) {
    const Vec2<Rational>& q = e == 0 ? p[k] : p[n - k];
    if (q != o) return q - o;
  }
  return {Rational(0), Rational(0)};
}

/// The sub-curve of the first parameter length s at end e.
HomogeneousCurve end_part(const HomogeneousCurve& h, int e, const Rational& s) {
  return e == 0 ? restrict_to(h, Rational(0), s) : restrict_to(h, Rational(1 - s), Rational(1));
}

}  // namespace

void resolve_zero_angles(Work& w) {
  const Rational tol = w.tolerance(), tol2 = tol * tol;
  for (int round = 0; round < 3; ++round) {
    std::vector<std::size_t> which;
    const CurveSet cur = w.current(&which);
    const InputCheckResult chk = w.check(cur);
    // piece -> (end -> s)
    std::map<std::size_t, std::map<int, Rational>> cuts;
    std::vector<Change> changes;
    for (const Violation& v : chk.violations) {
      if (v.kind != ViolationKind::zero_angle_corner) continue;
      const std::size_t pa = which[std::size_t(v.curve_a)], pb = which[std::size_t(v.curve_b)];
      const HomogeneousCurve ha = restricted(w.pieces[pa].curve), hb = restricted(w.pieces[pb].curve);
      for (int ea = 0; ea < 2; ++ea)
        for (int eb = 0; eb < 2; ++eb) {
          if (pa == pb && ea >= eb) continue;
          const Vec2<Rational> A = ea == 0 ? first_point(ha) : last_point(ha);
          const Vec2<Rational> B = eb == 0 ? first_point(hb) : last_point(hb);
          if (A != B) continue;
          const Vec2<Rational> da = outgoing(ha, ea), db = outgoing(hb, eb);
          if (sgn(cross(da, db)) != 0 || sgn(dot(da, db)) <= 0) continue;
          std::optional<Rational> s;
          Rational dev;
          for (int k = 4; k <= 60 && !s; ++k) {
            const Rational t = pow2(k);
            const HomogeneousCurve sa = end_part(ha, ea, t), sb = end_part(hb, eb, t);
            const Rational d = std::max(squared_chord_deviation(sa), squared_chord_deviation(sb));
            if (d <= tol2 && first_point(sa) != last_point(sa) && first_point(sb) != last_point(sb)) {
              s = t;
              dev = d;
            }
          }
          if (!s) continue;
          auto put = [&](std::size_t p, int e) {
            if (restricted(w.pieces[p].curve).degree() == 1) return;  // a line is its own chord
            auto& m = cuts[p];
            auto it = m.find(e);
            if (it == m.end() || *s < it->second) m[e] = *s;
          };
          put(pa, ea);
          put(pb, eb);
          Change c = w.change("zero_angle", "zero_angle_chord", pa,
                              "forms an angle-zero corner with " + curve_label(w, pb) + " " + v.where +
                                  ": the first parameter length " + rational_to_string(*s) +
                                  " of both curves at the corner replaced by its chord, which opens the corner");
          c.other = w.pieces[pb].source;
          c.other_id = w.set.curves[std::size_t(c.other)].id;
          c.displacement = sqrt_up(dev);
          changes.push_back(c);
        }
    }
    if (cuts.empty()) break;
    for (auto& c : changes) w.note(c);
    for (auto& [k, ends] : cuts) {
      const HomogeneousCurve h = restricted(w.pieces[k].curve);
      const std::string base = w.pieces[k].curve.id;
      const CurveRole role = w.pieces[k].curve.role;
      const long source = w.pieces[k].source;
      Rational lo = ends.count(0) ? ends[0] : Rational(0);
      Rational hi = ends.count(1) ? Rational(1 - ends[1]) : Rational(1);
      if (lo >= hi) {  // both ends on a short curve: the whole curve becomes its chord
        const std::size_t np = w.add(make_line(first_point(h), last_point(h), base + "/chord", role), source);
        w.replace(k, {{np, false}});
        continue;
      }
      std::vector<OrientedPiece> by;
      int idx = 0;
      if (sgn(lo) > 0) by.push_back({w.add(make_line(first_point(h), point_at(h, lo), base + "/" + std::to_string(++idx), role), source), false});
      by.push_back({w.add(make_curve(restrict_to(h, lo, hi), base + "/" + std::to_string(++idx), role), source), false});
      if (hi < 1) by.push_back({w.add(make_line(point_at(h, hi), last_point(h), base + "/" + std::to_string(++idx), role), source), false});
      w.replace(k, std::move(by));
    }
  }
}

}  // namespace bguard::clean
