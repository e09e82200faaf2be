#include "clean/intersections.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/input_checks.hpp"

namespace bguard::clean {

namespace {

struct DSub {
  std::vector<double> x, y, w;  // homogeneous
  double t0 = 0, t1 = 1;
  std::vector<double> ex, ey;   // Euclidean
  double box[4] = {0, 0, 0, 0};
  void update() {
    ex.resize(x.size());
    ey.resize(x.size());
    box[0] = box[1] = HUGE_VAL;
    box[2] = box[3] = -HUGE_VAL;
    for (std::size_t i = 0; i < x.size(); ++i) {
      ex[i] = x[i] / w[i];
      ey[i] = y[i] / w[i];
      box[0] = std::min(box[0], ex[i]);
      box[1] = std::min(box[1], ey[i]);
      box[2] = std::max(box[2], ex[i]);
      box[3] = std::max(box[3], ey[i]);
    }
  }
  double extent() const { return std::max(box[2] - box[0], box[3] - box[1]); }
  bool flat(double tol) const {
    const double dx = ex.back() - ex.front(), dy = ey.back() - ey.front();
    const double len = std::hypot(dx, dy);
    for (std::size_t i = 1; i + 1 < ex.size(); ++i) {
      const double vx = ex[i] - ex.front(), vy = ey[i] - ey.front();
      const double d = len > 0 ? std::abs(dx * vy - dy * vx) / len : std::hypot(vx, vy);
      if (d > tol) return false;
    }
    return true;
  }
  std::pair<DSub, DSub> halves() const {
    DSub l, r;
    const std::size_t m = x.size();
    l.x.resize(m), l.y.resize(m), l.w.resize(m), r.x.resize(m), r.y.resize(m), r.w.resize(m);
    std::vector<double> X = x, Y = y, W = w;
    for (std::size_t k = 0; k < m; ++k) {
      l.x[k] = X[0], l.y[k] = Y[0], l.w[k] = W[0];
      r.x[m - 1 - k] = X[m - 1 - k], r.y[m - 1 - k] = Y[m - 1 - k], r.w[m - 1 - k] = W[m - 1 - k];
      for (std::size_t i = 0; i + 1 < m - k; ++i) {
        X[i] = 0.5 * (X[i] + X[i + 1]);
        Y[i] = 0.5 * (Y[i] + Y[i + 1]);
        W[i] = 0.5 * (W[i] + W[i + 1]);
      }
    }
    const double mid = 0.5 * (t0 + t1);
    l.t0 = t0, l.t1 = mid, r.t0 = mid, r.t1 = t1;
    l.update();
    r.update();
    return {std::move(l), std::move(r)};
  }
};

DSub root(const HomogeneousCurve& h) {
  const DoubleCurve c = to_double_curve(h);
  DSub s;
  s.x = c.x, s.y = c.y, s.w = c.w;
  s.update();
  return s;
}

void newton(const DoubleCurve& a, const DoubleCurve& b, double& ta, double& tb) {
  for (int it = 0; it < 16; ++it) {
    double ax, ay, adx, ady, bx, by, bdx, bdy;
    eval_double(a, ta, &ax, &ay, &adx, &ady);
    eval_double(b, tb, &bx, &by, &bdx, &bdy);
    const double fx = ax - bx, fy = ay - by;
    const double det = -adx * bdy + bdx * ady;
    if (det == 0 || !std::isfinite(det)) return;
    const double dta = (fx * bdy - bdx * fy) / det;
    const double dtb = (ady * fx - adx * fy) / det;
    const double na = std::clamp(ta + dta, 0.0, 1.0), nb = std::clamp(tb + dtb, 0.0, 1.0);
    const bool done = std::abs(na - ta) < 1e-17 && std::abs(nb - tb) < 1e-17;
    ta = na, tb = nb;
    if (done) return;
  }
}

Rational pow2(int k) { return Rational(mpz_class(1), mpz_class(1) << k); }

/// The simplest rational within 2^-e of t, kept inside the open (0, 1).
Rational near_param(double t, int e) {
  const Rational c = rational_from_double(t), d = pow2(e);
  Rational lo = c - d, hi = c + d;
  if (lo <= 0) lo = 0;
  if (hi >= 1) hi = 1;
  return simplest_between(lo, hi);
}

struct Split {
  Rational t;
  Vec2<Rational> x;
};

/// Splits piece k at the given parameters with the given shared points.
std::vector<OrientedPiece> apply_splits(Work& w, std::size_t k, std::vector<Split> splits) {
  std::sort(splits.begin(), splits.end(), [](const Split& a, const Split& b) { return a.t < b.t; });
  splits.erase(std::unique(splits.begin(), splits.end(), [](const Split& a, const Split& b) { return a.t == b.t; }),
               splits.end());
  const HomogeneousCurve h = restricted(w.pieces[k].curve);
  const std::string base = w.pieces[k].curve.id;
  const CurveRole role = w.pieces[k].curve.role;
  const long source = w.pieces[k].source;
  std::vector<OrientedPiece> by;
  Rational at = 0;
  for (std::size_t i = 0; i <= splits.size(); ++i) {
    const Rational to = i < splits.size() ? splits[i].t : Rational(1);
    HomogeneousCurve sub = restrict_to(h, at, to);
    if (i > 0) sub = with_end_point(std::move(sub), 0, splits[i - 1].x);
    if (i < splits.size()) sub = with_end_point(std::move(sub), 1, splits[i].x);
    by.push_back({w.add(make_curve(sub, base + "/" + std::to_string(i + 1), role), source), false});
    at = to;
  }
  w.replace(k, by);
  return by;
}

bool is_line(const HomogeneousCurve& h) { return h.degree() == 1; }

}  // namespace

std::vector<Crossing> find_crossings(const HomogeneousCurve& a, const HomogeneousCurve& b, double flat_tol,
                                     std::size_t max_pair_tests) {
  std::vector<Crossing> raw;
  std::vector<std::pair<DSub, DSub>> stack;
  stack.push_back({root(a), root(b)});
  std::size_t tests = 0;
  while (!stack.empty() && tests++ < max_pair_tests) {
    auto [p, q] = std::move(stack.back());
    stack.pop_back();
    const double m = flat_tol;
    if (p.box[2] + m < q.box[0] || q.box[2] + m < p.box[0] || p.box[3] + m < q.box[1] || q.box[3] + m < p.box[1])
      continue;
    const bool fp = p.flat(flat_tol), fq = q.flat(flat_tol);
    if ((fp && fq) || (p.t1 - p.t0 < 1e-15 && q.t1 - q.t0 < 1e-15)) {
      const double d1x = p.ex.back() - p.ex.front(), d1y = p.ey.back() - p.ey.front();
      const double d2x = q.ex.back() - q.ex.front(), d2y = q.ey.back() - q.ey.front();
      const double den = d1x * d2y - d1y * d2x;
      if (den == 0) continue;
      const double ox = q.ex.front() - p.ex.front(), oy = q.ey.front() - p.ey.front();
      const double lam = (ox * d2y - oy * d2x) / den, mu = (ox * d1y - oy * d1x) / den;
      const double e = 1e-6;
      if (lam < -e || lam > 1 + e || mu < -e || mu > 1 + e) continue;
      raw.push_back({p.t0 + std::clamp(lam, 0.0, 1.0) * (p.t1 - p.t0), q.t0 + std::clamp(mu, 0.0, 1.0) * (q.t1 - q.t0)});
      continue;
    }
    // The larger one, flat or not: a long flat piece (a line) must shrink
    // too, or its box never prunes the other's halves.
    bool split_p;
    if (!fp && !fq) split_p = p.extent() >= q.extent();
    else if (!fp) split_p = !(q.extent() > 2 * p.extent());  // q flat
    else split_p = p.extent() > 2 * q.extent();              // p flat, q not
    if (split_p) {
      auto [l, r] = p.halves();
      stack.push_back({std::move(r), q});
      stack.push_back({std::move(l), std::move(q)});
    } else {
      auto [l, r] = q.halves();
      stack.push_back({p, std::move(r)});
      stack.push_back({std::move(p), std::move(l)});
    }
  }
  const DoubleCurve da = to_double_curve(a), db = to_double_curve(b);
  std::vector<Crossing> out;
  for (Crossing c : raw) {
    newton(da, db, c.ta, c.tb);
    bool dup = false;
    for (const auto& o : out)
      if (std::abs(o.ta - c.ta) < 1e-9 && std::abs(o.tb - c.tb) < 1e-9) dup = true;
    if (!dup) out.push_back(c);
  }
  return out;
}

void split_at_intersections(Work& w) {
  const Rational tol = w.tolerance(), tol2 = tol * tol;
  for (int round = 0; round < w.opt.intersection_rounds; ++round) {
    std::vector<std::size_t> which;
    const CurveSet cur = w.current(&which);
    const InputCheckResult chk = w.check(cur);
    std::map<std::size_t, std::vector<Split>> splits;
    struct Pending {
      std::size_t a, b;
      std::string kind, reason;
      double displacement;
    };
    std::vector<Pending> pending;
    for (const Violation& v : chk.violations) {
      if (v.kind != ViolationKind::intersection) continue;
      const std::size_t pa = which[std::size_t(v.curve_a)], pb = which[std::size_t(v.curve_b)];
      const HomogeneousCurve ha = restricted(w.pieces[pa].curve);
      if (pa == pb) {
        splits[pa].push_back({Rational(1, 2), point_at(ha, Rational(1, 2))});
        pending.push_back({pa, pb, "self_intersection_split",
                           "intersects itself " + v.where + ": bisected exactly at t = 1/2 so that the halves can be split at their crossing", 0.0});
        continue;
      }
      const HomogeneousCurve hb = restricted(w.pieces[pb].curve);
      const std::vector<Crossing> xs =
          find_crossings(ha, hb, w.size * std::ldexp(1.0, -40), w.opt.max_pair_tests);
      const Vec2<Rational> a0 = first_point(ha), a1 = last_point(ha), b0 = first_point(hb), b1 = last_point(hb);
      std::vector<Split> sa, sb;
      double worst = 0;
      bool exact_all = true;
      for (const Crossing& c : xs) {
        const double te = 1e-12;
        const int ea = c.ta < te ? 0 : (c.ta > 1 - te ? 1 : -1);
        const int eb = c.tb < te ? 0 : (c.tb > 1 - te ? 1 : -1);
        if (ea >= 0 && eb >= 0) continue;  // end meets end: shared (allowed) or apart (not a split)
        if (ea >= 0 || eb >= 0) {
          // T-junction: an end point P of one curve on the other (o).
          const bool a_end = ea >= 0;
          const Vec2<Rational> P = a_end ? (ea == 0 ? a0 : a1) : (eb == 0 ? b0 : b1);
          const HomogeneousCurve& ho = a_end ? hb : ha;
          const double to = a_end ? c.tb : c.ta;
          std::optional<Rational> t;
          for (int e = 4; e <= 48 && !t; e += 4) {
            const Rational s = near_param(to, e);
            if (point_at(ho, s) == P) t = s;
          }
          Rational d2 = 0;
          if (!t) {
            t = near_param(to, 46);
            const Vec2<Rational> d = point_at(ho, *t) - P;
            d2 = dot(d, d);
          }
          if (d2 > tol2 || *t <= 0 || *t >= 1) continue;
          (a_end ? sb : sa).push_back({*t, P});
          worst = std::max(worst, sqrt_up(d2));
          if (sgn(d2) != 0) exact_all = false;
          continue;
        }
        // Interior crossing: exact when rational.
        std::optional<std::pair<Rational, Rational>> ex;
        for (int e = 4; e <= 48 && !ex; e += 4) {
          const Rational s = near_param(c.ta, e), u = near_param(c.tb, e);
          const Vec2<Rational> X = point_at(ha, s);
          if (is_line(hb)) {
            const Vec2<Rational> d = b1 - b0;
            if (sgn(cross(d, Vec2<Rational>(X - b0))) == 0) {
              const Rational ub = dot(Vec2<Rational>(X - b0), d) / dot(d, d);
              if (ub > 0 && ub < 1) ex = {s, ub};
            }
            continue;
          }
          if (is_line(ha)) {
            const Vec2<Rational> Y = point_at(hb, u), d = a1 - a0;
            if (sgn(cross(d, Vec2<Rational>(Y - a0))) == 0) {
              const Rational ua = dot(Vec2<Rational>(Y - a0), d) / dot(d, d);
              if (ua > 0 && ua < 1) ex = {ua, u};
            }
            continue;
          }
          if (point_at(hb, u) == X) ex = {s, u};
        }
        if (ex) {
          const Vec2<Rational> X = point_at(ha, ex->first);
          sa.push_back({ex->first, X});
          sb.push_back({ex->second, X});
          continue;
        }
        const Rational s = near_param(c.ta, 46), u = near_param(c.tb, 46);
        const Vec2<Rational> XA = point_at(ha, s), XB = point_at(hb, u);
        const Vec2<Rational> d = XA - XB;
        const Rational d2 = dot(d, d);
        if (d2 > tol2 || s <= 0 || s >= 1 || u <= 0 || u >= 1) continue;
        // Move the line when one of them is a line, else the second curve.
        const Vec2<Rational> X = is_line(ha) && !is_line(hb) ? XB : XA;
        sa.push_back({s, X});
        sb.push_back({u, X});
        worst = std::max(worst, sqrt_up(d2));
        exact_all = false;
      }
      if (sa.empty() && sb.empty()) continue;
      for (auto& s : sa) splits[pa].push_back(s);
      for (auto& s : sb) splits[pb].push_back(s);
      const std::size_t nx = std::max(sa.size(), sb.size());
      pending.push_back({pa, pb, exact_all ? "split_exact" : "split_rounded",
                         std::string("intersects ") + curve_label(w, pb) + " " + v.where + ": " + std::to_string(nx) +
                             (nx == 1 ? " crossing" : " crossings") +
                             (exact_all ? " at rational parameters, split there exactly (shared end points)"
                                        : " at algebraic parameters, split at nearby rational parameters and the new "
                                          "end points snapped to one shared exact point"),
                         worst});
    }
    if (splits.empty()) break;
    for (const Pending& p : pending) {
      Change c = w.change("intersection", p.kind, p.a, p.reason);
      if (p.a != p.b) {
        c.other = w.pieces[p.b].source;
        c.other_id = w.set.curves[std::size_t(c.other)].id;
      }
      c.displacement = p.displacement;
      w.note(c);
    }
    for (auto& [k, s] : splits) apply_splits(w, k, std::move(s));
  }
}

}  // namespace bguard::clean
