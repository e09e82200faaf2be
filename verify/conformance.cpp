#include "verify/conformance.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/bezier.hpp"
#include "verify/mesh_edges.hpp"

namespace bguard::verify {

namespace {

std::string q(const Rational& x) {
  std::string s = rational_to_string(x);
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

/// Homogeneous sub-curve of `c` on [t0, t1] elevated to degree n: points
/// (w x, w y) and weights w, both as Poly so that core/bezier.hpp applies.
void homogeneous_piece(const InputCurve& c, const Rational& t0, const Rational& t1, int n, Poly<Rational>& xy,
                       Poly<Rational>& w) {
  const std::size_t k = c.poles.size();
  xy.resize(k);
  w.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    const Rational wi = c.weights.empty() ? Rational(1) : c.weights[i];
    xy[i] = {wi * c.poles[i].x, wi * c.poles[i].y};
    w[i] = {wi, Rational(0)};
  }
  xy = elevate_to(restrict_to(xy, t0, t1), std::size_t(n));
  w = elevate_to(restrict_to(w, t0, t1), std::size_t(n));
}

}  // namespace

const char* to_string(ConformanceMode m) { return m == ConformanceMode::exact ? "exact" : "rounded"; }

CheckResult check_conformance(const Mesh<Rational>& mesh, const CurveSet& curves, ConformanceMode mode,
                              bool* on_curves_exactly) {
  bool exactly = true;  // rounded mode: every compared point is also the exact one
  CheckResult r;
  r.name = "conformance";
  r.note = mode == ConformanceMode::exact
               ? "tagged edges compared exactly with the restricted, degree-elevated input curves; coverage of "
                 "each curve's [t_start, t_end] counted exactly"
               : "rounded mode: tagged edges compared exactly with the nearest doubles (ties to even) of the "
                 "restricted, degree-elevated input curves; coverage of each curve's [t_start, t_end] counted exactly";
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
    Poly<Rational> hxy, hw;
    homogeneous_piece(c, ce.t0, ce.t1, n, hxy, hw);
    const auto& pos = epos[ce.edge];
    const std::size_t base = std::size_t(ce.triangle) * per;
    bool ok = true;
    std::string why;
    // Ratios r_i = w'_i / w_i must be c * rho^i (Möbius reparametrisation).
    std::vector<Rational> ratio(n + 1);
    for (int s = 0; s <= n && ok; ++s) {
      const Rational& cw = hw[s].x;  // > 0: positive weights, convex combinations
      Vec2<Rational> expect(hxy[s].x / cw, hxy[s].y / cw);
      const Vec2<Rational>& got = mesh.control_points[base + pos[s]];
      if (rounded) {
        if (got != expect) exactly = false;
        for (Rational* v : {&expect.x, &expect.y})
          if (const double d = nearest_double(*v); std::isfinite(d)) *v = rational_from_double(d);
      }
      if (got != expect) {
        ok = false;
        why = "control point " + std::to_string(s) + " is (" + q(got.x) + ", " + q(got.y) + "), the curve's is (" +
              q(expect.x) + ", " + q(expect.y) + ")";
      }
      const Rational mw = mesh.weights.empty() ? Rational(1) : mesh.weights[base + pos[s]];
      ratio[s] = mw / cw;
    }
    for (int s = 0; s <= n && ok; ++s)
      if (sgn(ratio[s]) <= 0) ok = false, why = "weight " + std::to_string(s) + " is not positive";
    for (int s = 1; s < n && ok; ++s)
      if (ratio[s] * ratio[s] != ratio[s - 1] * ratio[s + 1])
        ok = false, why = "weights are not those of the curve up to a Möbius reparametrisation";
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
