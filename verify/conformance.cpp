#include "verify/conformance.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "core/bezier.hpp"
#include "core/rational_bezier.hpp"
#include "verify/mesh_edges.hpp"

namespace bguard::verify {

namespace {

std::string q(const Rational& x) {
  std::string s = rational_to_string(x);
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

Vec2<Rational> point(const HomogeneousCurve& h, std::size_t i) { return {h.xy[i].x / h.w[i], h.xy[i].y / h.w[i]}; }

std::string pt(const Vec2<Rational>& p) {
  std::string s(1, '(');
  s += q(p.x);
  s += ", ";
  s += q(p.y);
  s += ')';
  return s;
}

/// Möbius path: the points of `edge` (Euclidean `got`, weights `gw`) are those
/// of `expect` (homogeneous, the edge's degree; in rounded mode the expected
/// points are replaced by their nearest doubles) and the weight ratios are
/// c * rho^i with c, rho > 0. Empty string on success, else the reason.
/// `exact_points` (rounded mode) is cleared when a compared point differs
/// from the unrounded one.
std::string mobius_mismatch(const std::vector<Vec2<Rational>>& got, const std::vector<Rational>& gw,
                            const HomogeneousCurve& expect, bool rounded, bool& exact_points) {
  const std::size_t n = got.size() - 1;
  std::vector<Rational> ratio(n + 1);
  for (std::size_t s = 0; s <= n; ++s) {
    Vec2<Rational> e = point(expect, s);  // expect.w[s] > 0: positive weights, convex combinations
    if (rounded) {
      if (got[s] != e) exact_points = false;
      for (Rational* v : {&e.x, &e.y})
        if (const double d = nearest_double(*v); std::isfinite(d)) *v = rational_from_double(d);
    }
    if (got[s] != e) return "control point " + std::to_string(s) + " is " + pt(got[s]) + ", the curve's is " + pt(e);
    ratio[s] = gw[s] / expect.w[s];
  }
  for (std::size_t s = 0; s <= n; ++s)
    if (sgn(ratio[s]) <= 0) return "weight " + std::to_string(s) + " is not positive";
  for (std::size_t s = 1; s < n; ++s)
    if (ratio[s] * ratio[s] != ratio[s - 1] * ratio[s + 1])
      return "weights are not those of the curve up to a Möbius reparametrisation (ratio test fails at weight " +
             std::to_string(s) + ")";
  return {};
}

/// Common-factor path: the edge E* (homogeneous, degree m) and the curve piece
/// C* (homogeneous, degree k <= m) are the same parametrised curve up to a
/// common positive polynomial factor iff E_x C_w - C_x E_w and E_y C_w - C_y E_w
/// vanish identically (exact Bernstein products of degree m + k), all edge
/// weights are positive and the end points agree. Empty string on success.
std::string common_factor_mismatch(const HomogeneousCurve& E, const HomogeneousCurve& C) {
  const int m = int(E.degree()), k = int(C.degree());
  for (int s = 0; s <= m; ++s)
    if (sgn(E.w[s]) <= 0) return "weight " + std::to_string(s) + " is not positive";
  if (point(E, 0) != point(C, 0))
    return "start point " + pt(point(E, 0)) + " is not the curve's " + pt(point(C, 0));
  if (point(E, std::size_t(m)) != point(C, std::size_t(k)))
    return "end point " + pt(point(E, std::size_t(m))) + " is not the curve's " + pt(point(C, std::size_t(k)));
  std::vector<Rational> bm(m + 1), bk(k + 1);
  for (int i = 0; i <= m; ++i) bm[i] = binomial(m, i);
  for (int j = 0; j <= k; ++j) bk[j] = binomial(k, j);
  for (int r = 0; r <= m + k; ++r) {
    Rational hx, hy;  // times C(m+k, r): the Bernstein coefficient r of the product, up to that positive factor
    for (int i = std::max(0, r - k); i <= std::min(m, r); ++i) {
      const int j = r - i;
      const Rational c = bm[i] * bk[j];
      hx += c * (E.xy[i].x * C.w[j] - C.xy[j].x * E.w[i]);
      hy += c * (E.xy[i].y * C.w[j] - C.xy[j].y * E.w[i]);
    }
    const Rational br = binomial(m + k, r);
    if (sgn(hx) != 0 || sgn(hy) != 0)
      return std::string(sgn(hx) != 0 ? "E_x C_w - C_x E_w" : "E_y C_w - C_y E_w") + " has Bernstein coefficient " +
             std::to_string(r) + " (degree " + std::to_string(m + k) + ") = " + q((sgn(hx) != 0 ? hx : hy) / br) +
             ", not 0";
  }
  return {};
}

}  // namespace

const char* to_string(ConformanceMode m) { return m == ConformanceMode::exact ? "exact" : "rounded"; }

CheckResult check_conformance(const Mesh<Rational>& mesh, const CurveSet& curves, ConformanceMode mode,
                              bool* on_curves_exactly) {
  bool exactly = true;  // rounded mode: every accepted edge is also exactly on its curve
  CheckResult r;
  r.name = "conformance";
  r.note = mode == ConformanceMode::exact
               ? "tagged edges compared exactly with the restricted, degree-elevated input curves (weights up to a "
                 "Möbius reparametrisation, or the same parametrised curve up to a common positive polynomial "
                 "factor); coverage of each curve's [t_start, t_end] counted exactly"
               : "rounded mode: tagged edges compared exactly with the nearest doubles (ties to even) of the "
                 "restricted, degree-elevated input curves (rational curves: of the unit-end-weight form, points "
                 "and weights); coverage of each curve's [t_start, t_end] counted exactly";
  const bool rounded = mode == ConformanceMode::rounded;
  const int n = mesh.degree;
  const std::size_t per = mesh.points_per_triangle();
  const bool closed = mesh.domain == DomainMode::closed;
  std::vector<std::vector<std::pair<Rational, Rational>>> intervals(curves.curves.size());
  std::set<std::pair<std::int64_t, int>> seen;
  std::vector<std::vector<std::size_t>> epos(3);
  for (int e = 0; e < 3; ++e) epos[e] = edge_positions(n, e);

  for (std::size_t k = 0; k < mesh.curve_edges.size(); ++k) {
    const CurveEdge& ce = mesh.curve_edges[k];
    const std::string where = "curve_edges[" + std::to_string(k) + "] (triangle " + std::to_string(ce.triangle) +
                              ", edge " + std::to_string(ce.edge) + ")";
    if (ce.curve < 0 || std::size_t(ce.curve) >= curves.curves.size()) {
      r.add("curve_index", where + ": curve " + std::to_string(ce.curve) + " does not exist", ce.triangle);
      continue;
    }
    if (!seen.insert({ce.triangle, ce.edge}).second) {
      r.add("duplicate_tag", where + ": this triangle edge is tagged more than once", ce.triangle);
      continue;
    }
    const InputCurve& c = curves.curves[ce.curve];
    if (ce.t0 == ce.t1 || ce.t0 < c.t_start || ce.t0 > c.t_end || ce.t1 < c.t_start || ce.t1 > c.t_end) {
      r.add("bad_interval", where + ": [" + q(ce.t0) + ", " + q(ce.t1) + "] is empty or outside the curve's [" +
                                q(c.t_start) + ", " + q(c.t_end) + "]",
            ce.triangle);
      continue;
    }
    if (c.degree() > std::size_t(n)) {
      r.add("curve_degree", where + ": curve degree " + std::to_string(c.degree()) + " exceeds mesh degree " +
                                std::to_string(n),
            ce.triangle);
      continue;
    }
    const auto& pos = epos[ce.edge];
    const std::size_t base = std::size_t(ce.triangle) * per;
    // The edge as stored (Euclidean points, weights) and homogeneous, E*.
    std::vector<Vec2<Rational>> got(n + 1);
    std::vector<Rational> gw(n + 1);
    HomogeneousCurve E;
    E.xy.resize(n + 1);
    E.w.resize(n + 1);
    for (int s = 0; s <= n; ++s) {
      got[s] = mesh.control_points[base + pos[s]];
      gw[s] = mesh.weights.empty() ? Rational(1) : mesh.weights[base + pos[s]];
      E.xy[s] = gw[s] * got[s];
      E.w[s] = gw[s];
    }
    // The input curve on [t0, t1] in homogeneous form, C* (degree k).
    const HomogeneousCurve C = restrict_to(homogeneous(c), ce.t0, ce.t1);
    const bool rational_curve = !c.is_polynomial();
    const bool polynomial_only = !rational_curve && mesh.weights.empty();
    bool ok = true, edge_exact = true;
    std::string why;
    if (rounded && rational_curve && c.degree() + 1 <= std::size_t(n)) {
      // Canonical rational piece: the unit-end-weight form of the restriction,
      // elevated to n (= the form of the restriction elevated to n - 1: the
      // factor f depends only on the end weights, which elevation keeps).
      RationalPoly<Rational> U;
      try {
        U = unit_end_weight_form(elevate_to(C, std::size_t(n - 1)));
      } catch (const std::invalid_argument&) {
        ok = false, why = "the curve piece has a non-positive end weight";
      }
      for (int s = 0; s <= n && ok; ++s) {
        Vec2<Rational> e = U.p[s];
        Rational ew = U.w[s];
        if (got[s] != e || gw[s] != ew) edge_exact = false;
        for (Rational* v : {&e.x, &e.y, &ew})
          if (const double d = nearest_double(*v); std::isfinite(d)) *v = rational_from_double(d);
        if (got[s] != e)
          ok = false, why = "control point " + std::to_string(s) + " is " + pt(got[s]) +
                            ", the nearest doubles of the unit-end-weight form's are " + pt(e);
        else if (gw[s] != ew)
          ok = false, why = "weight " + std::to_string(s) + " is " + q(gw[s]) +
                            ", the nearest double of the unit-end-weight form's is " + q(ew);
      }
      if (!ok) {
        // An edge exactly on the curve (exact-mode rules) is accepted as well.
        bool unused = true;
        if (mobius_mismatch(got, gw, elevate_to(C, std::size_t(n)), false, unused).empty() ||
            common_factor_mismatch(E, C).empty())
          ok = true, edge_exact = true;
      }
    } else {
      why = mobius_mismatch(got, gw, elevate_to(C, std::size_t(n)), rounded, edge_exact);
      ok = why.empty();
      if (!ok && !polynomial_only) {
        // Not a Möbius image of the elevated piece: the same parametrised
        // curve up to a common positive polynomial factor is accepted too
        // (e.g. the unit-end-weight form, docs/formats.md).
        const std::string why2 = common_factor_mismatch(E, C);
        if (why2.empty()) ok = true, edge_exact = true;
        else why += "; nor the same parametrised curve up to a common factor: " + why2;
      }
    }
    if (ok && !edge_exact) exactly = false;
    if (!ok) {
      r.add("edge_not_on_curve", where + " on curve " + std::to_string(ce.curve) + " [" + q(ce.t0) + ", " +
                                     q(ce.t1) + "]: " + why,
            ce.triangle);
      continue;
    }
    intervals[ce.curve].push_back(ce.t0 < ce.t1 ? std::make_pair(ce.t0, ce.t1) : std::make_pair(ce.t1, ce.t0));
  }

  // Coverage: sweep the interval end points; between consecutive distinct
  // event points the count must be exactly the required multiplicity.
  for (std::size_t ci = 0; ci < curves.curves.size(); ++ci) {
    const InputCurve& c = curves.curves[ci];
    const int need = (closed && c.role == CurveRole::boundary) ? 1 : 2;
    std::vector<std::pair<Rational, int>> ev;
    for (const auto& [lo, hi] : intervals[ci]) {
      ev.emplace_back(lo, +1);
      ev.emplace_back(hi, -1);
    }
    std::sort(ev.begin(), ev.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::string name = "curve " + std::to_string(ci) + (c.id != std::to_string(ci) ? " (\"" + c.id + "\")" : "");
    if (ev.empty()) {
      r.add("coverage", name + " is not tagged on any edge (needs " + std::to_string(need) + "x coverage)");
      continue;
    }
    bool ok = true;
    std::string why;
    if (ev.front().first != c.t_start) ok = false, why = "[" + q(c.t_start) + ", " + q(ev.front().first) + "] uncovered";
    if (ok && ev.back().first != c.t_end) ok = false, why = "[" + q(ev.back().first) + ", " + q(c.t_end) + "] uncovered";
    int count = 0;
    for (std::size_t i = 0; i < ev.size() && ok; ++i) {
      count += ev[i].second;
      const bool last_at_point = i + 1 == ev.size() || ev[i + 1].first != ev[i].first;
      if (last_at_point && i + 1 < ev.size() && count != need)
        ok = false, why = "[" + q(ev[i].first) + ", " + q(ev[i + 1].first) + "] covered " + std::to_string(count) + "x";
    }
    if (!ok) r.add("coverage", name + ": needs " + std::to_string(need) + "x coverage of [" + q(c.t_start) + ", " +
                                   q(c.t_end) + "]; " + why);
  }
  if (on_curves_exactly) *on_curves_exactly = r.passed() && exactly;
  return r;
}

}  // namespace bguard::verify
