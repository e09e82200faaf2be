#include "backends/domain_sides.hpp"

#include <map>

namespace bguard {

namespace {

mpz_class binomial(unsigned n, unsigned k) {
  mpz_class r;
  mpz_bin_uiui(r.get_mpz_t(), n, k);
  return r;
}

/// Integral over [0,1] of x(t) y'(t) for one Bézier curve:
/// sum_i sum_j x_i n (y_{j+1} - y_j) C(n,i) C(n-1,j) / (C(2n-1, i+j) 2n).
Rational integral_x_dy(const Poly<Rational>& c) {
  const unsigned n = unsigned(c.size() - 1);
  Rational sum = 0;
  for (unsigned i = 0; i <= n; ++i)
    for (unsigned j = 0; j + 1 <= n; ++j) {
      const Rational dy = c[j + 1].y - c[j].y;
      if (dy == 0 || c[i].x == 0) continue;
      Rational w(binomial(n, i) * binomial(n - 1, j), binomial(2 * n - 1, i + j) * 2);
      w.canonicalize();
      sum += c[i].x * dy * w;
    }
  return sum * Rational(n);
}

bool box_excludes(const Poly<Rational>& c, const Vec2<Rational>& q) {
  bool lx = true, gx = true, ly = true, gy = true;
  for (const auto& p : c) {
    lx = lx && q.x < p.x;
    gx = gx && q.x > p.x;
    ly = ly && q.y < p.y;
    gy = gy && q.y > p.y;
  }
  return lx || gx || ly || gy;
}

/// Appends to `chain` a polygon homotopic to `c` in the plane minus q: the
/// control polygons of sub-curves whose bounding boxes exclude q.
bool homotopic_polygon(const Poly<Rational>& c, const Vec2<Rational>& q, int depth, std::vector<Vec2<Rational>>& out) {
  if (box_excludes(c, q)) {
    out.insert(out.end(), c.begin(), c.end() - 1);  // the last point starts the next piece
    return true;
  }
  if (depth > 200) return false;
  auto [l, r] = bisect(c);
  return homotopic_polygon(l, q, depth + 1, out) && homotopic_polygon(r, q, depth + 1, out);
}

int sign(const Rational& v) { return sgn(v); }

}  // namespace

Rational signed_area(const std::vector<const Poly<Rational>*>& chain) {
  Rational a = 0;
  for (const auto* c : chain) a += integral_x_dy(*c);
  return a;
}

int winding_number(const Vec2<Rational>& q, const std::vector<const Poly<Rational>*>& chain) {
  std::vector<Vec2<Rational>> poly;
  for (const auto* c : chain)
    if (!homotopic_polygon(*c, q, 0, poly)) return -1000;
  int w = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    const int o = sign(Rational((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)));
    if (a.y <= q.y && b.y > q.y && o > 0) ++w;
    else if (b.y <= q.y && a.y > q.y && o < 0) --w;
  }
  return w;
}

DomainSides decide_domain_sides(const CurveSet& set, const std::vector<Poly<Rational>>& curves, DomainMode requested) {
  DomainSides out;
  out.sides.assign(curves.size(), CurveSides{});
  if (requested == DomainMode::bbox) {
    out.mode = DomainMode::bbox;
    return out;
  }
  // Endpoint incidences of boundary curves: (curve, end) with end 0 = start, 1 = end.
  std::map<Vec2<Rational>, std::vector<std::pair<std::size_t, int>>> at;
  std::vector<std::size_t> boundary;
  for (std::size_t k = 0; k < curves.size(); ++k)
    if (set.curves[k].role == CurveRole::boundary) {
      boundary.push_back(k);
      at[curves[k].front()].push_back({k, 0});
      at[curves[k].back()].push_back({k, 1});
    }
  auto give_up = [&](std::string why, long curve) {
    if (requested == DomainMode::auto_detect) {
      out = DomainSides{};
      out.mode = DomainMode::bbox;
      out.sides.assign(curves.size(), CurveSides{});
      return out;
    }
    out.error = std::move(why);
    out.error_curve = curve;
    return out;
  };
  if (boundary.empty()) return give_up("closed domain requested but there are no boundary curves", -1);
  for (const auto& [p, inc] : at)
    if (inc.size() != 2) {
      const std::string where = "(" + std::to_string(p.x.get_d()) + ", " + std::to_string(p.y.get_d()) + ")";
      if (inc.size() % 2 == 0)
        return give_up(std::to_string(inc.size()) + " boundary curve ends meet at " + where +
                           ": boundary loops touch there (a pinched domain), which a closed domain cannot have "
                           "(mark the curves interface, or use --domain bbox)",
                       long(inc.front().first));
      return give_up("boundary curves do not form closed loops: " + std::to_string(inc.size()) +
                         " boundary curve end" + (inc.size() == 1 ? "" : "s") + " at " + where,
                     long(inc.front().first));
    }
  // Trace loops.
  std::vector<int> loop_of(curves.size(), -1), orient(curves.size(), 0);
  std::vector<std::vector<std::size_t>> loops;
  for (std::size_t start : boundary) {
    if (loop_of[start] != -1) continue;
    std::vector<std::size_t> loop;
    std::size_t k = start;
    int dir = 1;
    while (loop_of[k] == -1) {
      loop_of[k] = int(loops.size());
      orient[k] = dir;
      loop.push_back(k);
      const Vec2<Rational>& exit = dir > 0 ? curves[k].back() : curves[k].front();
      const auto& inc = at[exit];
      const auto& other = (inc[0].first == k && inc[0].second == (dir > 0 ? 1 : 0)) ? inc[1] : inc[0];
      k = other.first;
      dir = other.second == 0 ? 1 : -1;
    }
    loops.push_back(std::move(loop));
  }
  std::vector<std::vector<const Poly<Rational>*>> chains(loops.size());
  std::vector<Poly<Rational>> reversed_storage;  // reversed curves for winding chains
  reversed_storage.reserve(boundary.size());
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (std::size_t k : loops[l]) {
      if (orient[k] > 0) chains[l].push_back(&curves[k]);
      else {
        reversed_storage.emplace_back(curves[k].rbegin(), curves[k].rend());
        chains[l].push_back(&reversed_storage.back());
      }
    }
  std::vector<int> area_sign(loops.size()), depth(loops.size(), 0);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    area_sign[l] = sgn(signed_area(chains[l]));
    if (area_sign[l] == 0) return give_up("boundary loop encloses zero area", long(loops[l].front()));
  }
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (std::size_t m = 0; m < loops.size(); ++m) {
      if (l == m) continue;
      const int w = winding_number(curves[loops[l].front()].front(), chains[m]);
      if (w == -1000) return give_up("could not decide loop nesting (budget)", long(loops[l].front()));
      if (w != 0) ++depth[l];
    }
  for (std::size_t k : boundary) {
    const int l = loop_of[k];
    const bool loop_left_inside = (area_sign[l] > 0) != (depth[l] % 2 == 1);
    const bool left_inside = loop_left_inside != (orient[k] < 0);
    out.sides[k] = CurveSides{left_inside, !left_inside};
  }
  // Interface and feature curves must lie inside the domain.
  for (std::size_t k = 0; k < curves.size(); ++k) {
    if (set.curves[k].role == CurveRole::boundary) continue;
    const Vec2<Rational> mid = evaluate(curves[k], Rational(1, 2));
    int inside = 0;
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const int w = winding_number(mid, chains[l]);
      if (w == -1000) return give_up("could not decide whether the curve lies inside the domain", long(k));
      if (w != 0) ++inside;
    }
    if (inside % 2 == 0) return give_up(std::string(to_string(set.curves[k].role)) + " curve lies outside the closed domain", long(k));
  }
  out.mode = DomainMode::closed;
  out.loops = loops.size();
  return out;
}

}  // namespace bguard
