#include "backends/domain_sides.hpp"

#include <map>
#include <optional>

#include "core/loop_area.hpp"

namespace bguard {

namespace {

/// Pieces the area enclosure of one rational loop may use (as the verifier's budget order).
constexpr std::size_t kMaxAreaPieces = 1 << 16;

/// Sign of the area of a loop: polynomial curves' integrals exactly, the
/// rational ones (`rational[i]` set) by core/loop_area.hpp's enclosure.
std::optional<int> loop_area_sign(const std::vector<const Poly<Rational>*>& chain,
                                  const std::vector<const HomogeneousCurve*>& rational) {
  std::vector<HomogeneousCurve> pieces;
  Rational exact = 0;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (rational[i]) pieces.push_back(*rational[i]);
    else exact += integral_x_dy(*chain[i]);
  }
  if (pieces.empty()) return sgn(exact);
  return area_sign(exact, std::move(pieces), kMaxAreaPieces);
}

/// Winding number of the loop around q, each curve as what it is.
std::optional<int> winding_number(const Vec2<Rational>& q, const std::vector<const Poly<Rational>*>& chain,
                                  const std::vector<const HomogeneousCurve*>& rational) {
  std::vector<HomogeneousCurve> hs;
  for (std::size_t i = 0; i < chain.size(); ++i)
    if (rational[i]) hs.push_back(*rational[i]);
    else hs.push_back(HomogeneousCurve{*chain[i], std::vector<Rational>(chain[i]->size(), Rational(1))});
  return bguard::winding_number(q, hs);
}

}  // namespace

DomainSides decide_domain_sides(const CurveSet& set, const std::vector<Poly<Rational>>& curves, DomainMode requested,
                                const std::vector<std::optional<HomogeneousCurve>>* rational) {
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
  // Rational curves enter as what they are (their homogeneous restriction):
  // their unit-end-weight control points as a polynomial curve would be a
  // different curve, which can wind differently around a nearby loop's vertex.
  auto hom_of = [&](std::size_t k) -> const HomogeneousCurve* {
    return rational && k < rational->size() && (*rational)[k] ? &*(*rational)[k] : nullptr;
  };
  std::vector<std::vector<const Poly<Rational>*>> chains(loops.size());
  std::vector<std::vector<const HomogeneousCurve*>> rchains(loops.size());
  std::vector<Poly<Rational>> reversed_storage;  // reversed curves for winding chains
  std::vector<HomogeneousCurve> reversed_hom;
  reversed_storage.reserve(boundary.size());
  reversed_hom.reserve(boundary.size());
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (std::size_t k : loops[l]) {
      const HomogeneousCurve* h = hom_of(k);
      if (orient[k] > 0) {
        chains[l].push_back(&curves[k]);
        rchains[l].push_back(h);
      } else {
        reversed_storage.emplace_back(curves[k].rbegin(), curves[k].rend());
        chains[l].push_back(&reversed_storage.back());
        if (h) reversed_hom.push_back(reversed(*h));
        rchains[l].push_back(h ? &reversed_hom.back() : nullptr);
      }
    }
  std::vector<int> area_sign(loops.size()), depth(loops.size(), 0);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto s = loop_area_sign(chains[l], rchains[l]);
    if (!s) return give_up("could not decide the orientation of a boundary loop of rational curves (budget)",
                           long(loops[l].front()));
    area_sign[l] = *s;
    if (area_sign[l] == 0) return give_up("boundary loop encloses zero area", long(loops[l].front()));
  }
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (std::size_t m = 0; m < loops.size(); ++m) {
      if (l == m) continue;
      const auto w = winding_number(curves[loops[l].front()].front(), chains[m], rchains[m]);
      if (!w) return give_up("could not decide loop nesting (budget)", long(loops[l].front()));
      if (*w != 0) ++depth[l];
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
    Vec2<Rational> mid;
    if (const HomogeneousCurve* h = hom_of(k)) {
      const Vec2<Rational> xy = evaluate(h->xy, Rational(1, 2));
      Poly<Rational> w;
      for (const auto& x : h->w) w.push_back({x, Rational(0)});
      const Rational wm = evaluate(w, Rational(1, 2)).x;
      mid = {xy.x / wm, xy.y / wm};
    } else {
      mid = evaluate(curves[k], Rational(1, 2));
    }
    int inside = 0;
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const auto w = winding_number(mid, chains[l], rchains[l]);
      if (!w) return give_up("could not decide whether the curve lies inside the domain", long(k));
      if (*w != 0) ++inside;
    }
    if (inside % 2 == 0) return give_up(std::string(to_string(set.curves[k].role)) + " curve lies outside the closed domain", long(k));
  }
  out.mode = DomainMode::closed;
  out.loops = loops.size();
  return out;
}

}  // namespace bguard
