#include "verify/partition.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "core/bezier.hpp"
#include "core/loop_area.hpp"
#include "core/rational_bezier.hpp"
#include "verify/mesh_edges.hpp"

namespace bguard::verify {

namespace {


/// Winding number contribution bookkeeping for a closed chain of Bézier pieces
/// around q: each piece is bisected until the bounding box of its control
/// points excludes q; then the piece and its chord are homotopic in the plane
/// minus q (both lie in that convex box), so the chord replaces it. Returns
/// false when `depth_budget` is exhausted (q on or extremely near the chain).
/// A rational piece with positive weights (homogeneous form) lies in the
/// convex hull of its Euclidean control points too, and rational de Casteljau
/// (RBG eqs. 2-3) keeps its weights positive, so the same argument holds.
const Poly<Rational>& control_points(const Poly<Rational>& c) { return c; }
Poly<Rational> control_points(const HomogeneousCurve& h) { return euclidean_points(h); }

template <class Curve>
bool add_chords(const Curve& piece, const Vec2<Rational>& q, int depth, std::vector<Vec2<Rational>>& chain) {
  const auto& c = control_points(piece);
  Rational xmin = c[0].x, xmax = c[0].x, ymin = c[0].y, ymax = c[0].y;
  for (const auto& p : c) {
    xmin = std::min(xmin, p.x); xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y); ymax = std::max(ymax, p.y);
  }
  if (q.x < xmin || q.x > xmax || q.y < ymin || q.y > ymax) {
    chain.push_back(c.back());
    return true;
  }
  if (depth == 0) return false;
  auto [l, r] = bisect(piece);
  return add_chords(l, q, depth - 1, chain) && add_chords(r, q, depth - 1, chain);
}

/// Exact winding number of a closed polygon around q (q not on the polygon).
int polygon_winding(const std::vector<Vec2<Rational>>& poly, const Vec2<Rational>& q) {
  int wn = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2<Rational>& a = poly[i];
    const Vec2<Rational>& b = poly[(i + 1) % poly.size()];
    const int side = sgn(cross(b - a, q - a));
    if (a.y <= q.y) {
      if (b.y > q.y && side > 0) ++wn;
    } else if (b.y <= q.y && side < 0) {
      --wn;
    }
  }
  return wn;
}

}  // namespace


namespace {
/// Balanced (pairwise) summation: adding thousands of fractions one by one
/// grows one huge common denominator step by step (quadratic cost); a
/// pairwise tree keeps the operands of each addition of similar size.
Rational balanced_sum(std::vector<Rational> terms) {
  while (terms.size() > 1) {
    std::size_t k = 0;
    for (std::size_t i = 0; i + 1 < terms.size(); i += 2) terms[k++] = terms[i] + terms[i + 1];
    if (terms.size() % 2) terms[k++] = terms.back();
    terms.resize(k);
  }
  return terms.empty() ? Rational(0) : terms.front();
}
}  // namespace

CheckResult check_partition(const Mesh<Rational>& mesh, const CurveSet& curves, PartitionFigures* figures,
                            ConformanceMode mode) {
  CheckResult r;
  r.name = "partition";
  PartitionFigures fig;
  const int n = mesh.degree;
  const std::size_t per = mesh.points_per_triangle();
  const bool closed = mesh.domain == DomainMode::closed;
  const bool rational = !mesh.weights.empty();
  r.note = closed ? "closed mode: boundary = boundary-role curves, loops oriented by nesting depth"
                  : "bbox mode: boundary = the rectangle, each side tiled once counter-clockwise";
  std::vector<std::vector<std::size_t>> epos(3);
  for (int e = 0; e < 3; ++e) epos[e] = edge_positions(n, e);
  auto edge_poly = [&](std::size_t t, int e) {
    Poly<Rational> p(n + 1);
    for (int s = 0; s <= n; ++s) p[s] = mesh.control_points[t * per + epos[e][s]];
    return p;
  };
  // Rational meshes: the edge in homogeneous form (w x, w y; w).
  auto edge_homogeneous = [&](std::size_t t, int e) {
    HomogeneousCurve h;
    h.xy.resize(n + 1);
    h.w.resize(n + 1);
    for (int s = 0; s <= n; ++s) {
      h.w[s] = mesh.weights[t * per + epos[e][s]];
      h.xy[s] = h.w[s] * mesh.control_points[t * per + epos[e][s]];
    }
    return h;
  };

  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      r.add("degenerate_triangle", "triangle " + std::to_string(t) + " repeats a vertex", std::int64_t(t));
  }

  // Boundary half-edges: used by one triangle only; interior: two, opposite.
  struct Half { std::int64_t t; int e; std::int64_t from, to; };
  std::vector<Half> boundary;
  // Interior edges whose two sides carry the same curve (reversed) contribute
  // exactly opposite integrals of x dy to the area sum: they are skipped there
  // (the exact integrals of huge rationals are the cost of that sum).
  std::vector<char> cancels(3 * mesh.triangles.size(), 0);
  const EdgeMap em = build_edge_map(mesh);
  for (const auto& [key, uses] : em) {
    if (uses.size() > 2) {
      r.add("non_manifold_edge", "edge (" + std::to_string(key.first) + ", " + std::to_string(key.second) + ") is used by " +
                                     std::to_string(uses.size()) + " triangles",
            uses[0].triangle);
    } else if (uses.size() == 2) {
      if (uses[0].forward == uses[1].forward) {
        r.add("inconsistent_orientation", "triangles " + std::to_string(uses[0].triangle) + " and " +
                                              std::to_string(uses[1].triangle) + " traverse their shared edge the same way",
              uses[0].triangle);
      } else {
        const auto& p0 = epos[uses[0].edge];
        const auto& p1 = epos[uses[1].edge];
        const std::size_t b0 = std::size_t(uses[0].triangle) * per, b1 = std::size_t(uses[1].triangle) * per;
        bool same = true;
        for (int k = 0; k <= n && same; ++k) same = mesh.control_points[b0 + p0[k]] == mesh.control_points[b1 + p1[n - k]];
        if (same) cancels[3 * std::size_t(uses[0].triangle) + uses[0].edge] = cancels[3 * std::size_t(uses[1].triangle) + uses[1].edge] = 1;
      }
    } else {
      auto [u, v] = edge_vertices(mesh.triangles[uses[0].triangle], uses[0].edge);
      boundary.push_back({uses[0].triangle, uses[0].edge, u, v});
    }
  }

  // At most one boundary fan per vertex (no bow-ties).
  std::map<std::int64_t, int> out_deg, in_deg;
  for (const Half& h : boundary) ++out_deg[h.from], ++in_deg[h.to];
  for (const auto& [v, d] : out_deg)
    if (d != 1 || in_deg[v] != 1)
      r.add("non_manifold_vertex", "vertex " + std::to_string(v) + " has " + std::to_string(d) + " outgoing and " +
                                       std::to_string(in_deg[v]) + " incoming boundary edges");
  for (const auto& [v, d] : in_deg)
    if (!out_deg.count(v)) r.add("non_manifold_vertex", "vertex " + std::to_string(v) + " has no outgoing boundary edge");

  std::map<std::pair<std::int64_t, int>, const CurveEdge*> tag;
  for (const CurveEdge& ce : mesh.curve_edges) tag.emplace(std::make_pair(ce.triangle, ce.edge), &ce);
  auto curve_of = [&](std::int64_t t, int e) -> const CurveEdge* {
    auto it = tag.find({t, e});
    if (it == tag.end() || it->second->curve < 0 || std::size_t(it->second->curve) >= curves.curves.size()) return nullptr;
    return it->second;
  };

  std::vector<Rational> loop_area;  // per loop, signed, as traversed by the mesh
  std::vector<int> loop_depth;
  if (closed) {
    std::set<std::pair<std::int64_t, int>> is_boundary;
    for (const Half& h : boundary) {
      is_boundary.insert({h.t, h.e});
      const CurveEdge* ce = curve_of(h.t, h.e);
      if (!ce || curves.curves[ce->curve].role != CurveRole::boundary)
        r.add("boundary_not_on_domain", "boundary edge " + std::to_string(h.e) + " of triangle " + std::to_string(h.t) +
                                            " is not tagged with a boundary curve",
              h.t);
    }
    for (const CurveEdge& ce : mesh.curve_edges)
      if (ce.curve >= 0 && std::size_t(ce.curve) < curves.curves.size() &&
          curves.curves[ce.curve].role == CurveRole::boundary && !is_boundary.count({ce.triangle, ce.edge}))
        r.add("boundary_curve_inside", "triangle " + std::to_string(ce.triangle) + " edge " + std::to_string(ce.edge) +
                                           " is tagged with boundary curve " + std::to_string(ce.curve) +
                                           " but is not on the mesh boundary",
              ce.triangle);
  } else {
    const Vec2<Rational>& lo = mesh.rectangle[0];
    const Vec2<Rational>& hi = mesh.rectangle[1];
    if (!(lo.x < hi.x && lo.y < hi.y)) r.add("boundary_not_on_domain", "domain rectangle is empty");
    // side 0 bottom (+x), 1 right (+y), 2 top (-x), 3 left (-y)
    std::vector<std::vector<std::pair<Rational, Rational>>> side(4);
    for (const Half& h : boundary) {
      const Poly<Rational> p = edge_poly(std::size_t(h.t), h.e);
      auto all = [&](auto pred) { return std::all_of(p.begin(), p.end(), pred); };
      int s = -1;
      if (all([&](const Vec2<Rational>& q) { return q.y == lo.y; })) s = 0;
      else if (all([&](const Vec2<Rational>& q) { return q.x == hi.x; })) s = 1;
      else if (all([&](const Vec2<Rational>& q) { return q.y == hi.y; })) s = 2;
      else if (all([&](const Vec2<Rational>& q) { return q.x == lo.x; })) s = 3;
      if (s < 0) {
        r.add("boundary_not_on_domain", "boundary edge " + std::to_string(h.e) + " of triangle " + std::to_string(h.t) +
                                            " does not lie on a side of the domain rectangle",
              h.t);
        continue;
      }
      const Rational a = (s % 2 == 0) ? p.front().x : p.front().y;
      const Rational b = (s % 2 == 0) ? p.back().x : p.back().y;
      const bool increasing = a < b;
      if (increasing != (s < 2)) {
        r.add("boundary_direction", "boundary edge " + std::to_string(h.e) + " of triangle " + std::to_string(h.t) +
                                        " runs clockwise along the rectangle",
              h.t);
        continue;
      }
      side[s].emplace_back(std::min(a, b), std::max(a, b));
    }
    for (int s = 0; s < 4; ++s) {
      auto& v = side[s];
      std::sort(v.begin(), v.end());
      const Rational from = (s % 2 == 0) ? lo.x : lo.y, to = (s % 2 == 0) ? hi.x : hi.y;
      bool ok = !v.empty() && v.front().first == from && v.back().second == to;
      for (std::size_t i = 1; i < v.size() && ok; ++i) ok = v[i - 1].second == v[i].first;
      static const char* names[4] = {"bottom", "right", "top", "left"};
      if (!ok) r.add("boundary_coverage", std::string("the ") + names[s] + " side of the rectangle is not tiled exactly once");
    }
    loop_area.push_back((hi.x - lo.x) * (hi.y - lo.y));
    loop_depth.push_back(0);
  }

  // Boundary loops (closed mode): follow the boundary half-edges.
  if (closed && r.status == CheckStatus::passed) {
    std::map<std::int64_t, std::size_t> next;
    for (std::size_t i = 0; i < boundary.size(); ++i) next[boundary[i].from] = i;
    std::vector<int> loop_of(boundary.size(), -1);
    std::vector<std::vector<std::size_t>> loops;
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      if (loop_of[i] >= 0) continue;
      std::vector<std::size_t> L;
      for (std::size_t k = i; loop_of[k] < 0; k = next[boundary[k].to]) {
        loop_of[k] = int(loops.size());
        L.push_back(k);
      }
      loops.push_back(std::move(L));
    }
    fig.boundary_loops = loops.size();
    // Each boundary curve must lie in one loop and be traversed in one direction;
    // the loop's area is then the sum of its curves' integrals (input data).
    std::map<std::int64_t, std::pair<int, int>> curve_loop_dir;  // curve -> (loop, +-1)
    bool dir_ok = true;
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      const CurveEdge* ce = curve_of(boundary[i].t, boundary[i].e);
      const int dir = ce->t0 < ce->t1 ? 1 : -1;
      auto [it, fresh] = curve_loop_dir.emplace(ce->curve, std::make_pair(loop_of[i], dir));
      if (!fresh && (it->second.first != loop_of[i] || it->second.second != dir)) {
        dir_ok = false;
        r.add("boundary_direction", "boundary curve " + std::to_string(ce->curve) +
                                        " is traversed in both directions or by two boundary loops");
      }
    }
    if (dir_ok) {
      // Loop areas: exact integrals of the polynomial pieces (and of rational
      // pieces with Möbius weights, which are reparametrised polynomial
      // curves) plus, for genuinely rational pieces, an exact enclosure that
      // decides the sign (area_sign; their area is not rational in general).
      std::vector<Rational> exact_part(loops.size());
      std::vector<std::vector<HomogeneousCurve>> pieces(loops.size());
      bool weights_ok = true;
      if (mode == ConformanceMode::exact) {
        for (const auto& [c, ld] : curve_loop_dir) {
          const InputCurve& ic = curves.curves[c];
          if (ic.is_polynomial()) {
            exact_part[ld.first] += ld.second * integral_x_dy(restrict_to(ic.poles, ic.t_start, ic.t_end));
            continue;
          }
          HomogeneousCurve h = restrict_to(homogeneous(ic), ic.t_start, ic.t_end);
          if (!positive_weights(h.w)) weights_ok = false;
          else if (geometric_weights(h.w)) exact_part[ld.first] += ld.second * integral_x_dy(euclidean_points(h));
          else pieces[ld.first].push_back(ld.second > 0 ? std::move(h) : reversed(std::move(h)));
        }
      } else {
        // The rounded domain: its boundary is the mesh's boundary edges.
        for (std::size_t a = 0; a < loops.size(); ++a) {
          std::vector<Rational> terms;
          terms.reserve(loops[a].size());
          for (std::size_t k : loops[a]) {
            const std::size_t t = std::size_t(boundary[k].t);
            const int e = boundary[k].e;
            if (!rational) {
              terms.push_back(integral_x_dy(edge_poly(t, e)));
              continue;
            }
            HomogeneousCurve h = edge_homogeneous(t, e);
            if (!positive_weights(h.w)) weights_ok = false;
            else if (geometric_weights(h.w)) terms.push_back(integral_x_dy(edge_poly(t, e)));
            else pieces[a].push_back(std::move(h));
          }
          exact_part[a] = balanced_sum(std::move(terms));
        }
      }
      // Nesting depth: how many other loops wind around a point of this loop.
      loop_depth.assign(loops.size(), 0);
      bool decided = weights_ok;
      for (std::size_t a = 0; a < loops.size() && decided && loops.size() > 1; ++a) {
        const Half& h = boundary[loops[a][0]];
        const Vec2<Rational> q = rational ? euclidean_points(bisect(edge_homogeneous(std::size_t(h.t), h.e)).first).back()
                                          : evaluate(edge_poly(std::size_t(h.t), h.e), Rational(1, 2));
        for (std::size_t b = 0; b < loops.size() && decided; ++b) {
          if (a == b) continue;
          std::vector<Vec2<Rational>> chain;
          for (std::size_t k : loops[b]) {
            const std::size_t t = std::size_t(boundary[k].t);
            const int e = boundary[k].e;
            if (!(rational ? add_chords(edge_homogeneous(t, e), q, 48, chain) : add_chords(edge_poly(t, e), q, 48, chain)))
              decided = false;
          }
          if (decided && polygon_winding(chain, q) != 0) ++loop_depth[a];
        }
      }
      if (!weights_ok) {
        // No convex hull property: nothing is decided here (the regularity
        // check rejects non-positive mesh weights; one loop needs no test).
        if (loops.size() > 1)
          r.add("loop_nesting", "a boundary piece has a non-positive weight: loop nesting and orientation are not decided",
                -1, CheckStatus::undecided);
      } else if (!decided) {
        r.add("loop_nesting", "the nesting of the boundary loops could not be decided within the subdivision budget",
              -1, CheckStatus::undecided);
      } else {
        bool all_exact = true;
        loop_area.assign(loops.size(), Rational(0));
        for (std::size_t a = 0; a < loops.size(); ++a) {
          int sign = 0;
          if (pieces[a].empty()) {
            loop_area[a] = exact_part[a];
            sign = sgn(exact_part[a]);
          } else {
            all_exact = false;
            const std::size_t budget = 64 * pieces[a].size() + 4096;
            const std::optional<int> s = area_sign(exact_part[a], std::move(pieces[a]), budget);
            if (!s) {
              // One loop: its orientation is forced by the positive elements
              // (the preimage count equals the boundary's winding number,
              // which cannot be negative), so only several loops need it.
              if (loops.size() > 1)
                r.add("loop_orientation_undecided", "the orientation of boundary loop " + std::to_string(a) +
                                                        " (rational pieces) was not decided within the subdivision budget",
                      -1, CheckStatus::undecided);
              continue;
            }
            sign = *s;
          }
          const int want = loop_depth[a] % 2 == 0 ? 1 : -1;
          if (sign != want)
            r.add("loop_orientation", "boundary loop " + std::to_string(a) + " (nesting depth " +
                                          std::to_string(loop_depth[a]) + ") is oriented " +
                                          (sign > 0 ? "counter-clockwise" : sign < 0 ? "clockwise" : "with zero area") +
                                          ": the mesh lies on the wrong side of it");
        }
        if (!all_exact) loop_area.clear();  // no exact area for the cross-check
      }
    }
  }

  // Interior vertices wrapped exactly once: count incident corners whose
  // sector (from the outgoing to the incoming edge tangent, counter-clockwise,
  // < pi when regular) contains the direction +x (half-open on its start).
  {
    std::vector<char> on_boundary(mesh.vertices.size(), 0);
    for (const Half& h : boundary) on_boundary[h.from] = on_boundary[h.to] = 1;
    std::vector<int> wraps(mesh.vertices.size(), 0);
    const std::size_t pos_a_b = bernstein_index(n, n - 1, 1), pos_a_c = bernstein_index(n, n - 1, 0);
    const std::size_t pos_b_c = bernstein_index(n, 0, n - 1), pos_b_a = bernstein_index(n, 1, n - 1);
    const std::size_t pos_c_a = bernstein_index(n, 1, 0), pos_c_b = bernstein_index(n, 0, 1);
    const std::size_t pos_corner[3] = {bernstein_index(n, n, 0), bernstein_index(n, 0, n), bernstein_index(n, 0, 0)};
    const std::size_t pos_next[3] = {pos_a_b, pos_b_c, pos_c_a}, pos_prev[3] = {pos_a_c, pos_b_a, pos_c_b};
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int c = 0; c < 3; ++c) {
        const std::int64_t v = mesh.triangles[t][c];
        if (on_boundary[v]) continue;
        // With ray = (1, 0): cross(d1, ray) = -d1.y and cross(ray, d2) = d2.y,
        // so the test compares y coordinates (exact comparisons, no
        // differences of long fractions to canonicalise).
        const Rational& oy = mesh.control_points[t * per + pos_corner[c]].y;
        const Rational& y1 = mesh.control_points[t * per + pos_next[c]].y;  // d1 = next - o
        const Rational& y2 = mesh.control_points[t * per + pos_prev[c]].y;  // d2 = prev - o
        if (y1 < oy && y2 >= oy) ++wraps[v];
      }
    std::vector<char> used(mesh.vertices.size(), 0);
    for (const auto& tri : mesh.triangles) used[tri[0]] = used[tri[1]] = used[tri[2]] = 1;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
      if (used[v] && !on_boundary[v]) {
        ++fig.interior_vertices;
        if (wraps[v] != 1)
          r.add("vertex_winding", "interior vertex " + std::to_string(v) + " is wrapped " + std::to_string(wraps[v]) +
                                      " times by its triangles");
      }
  }

  // Exact area cross-check (polynomial meshes).
  if (!rational && r.status == CheckStatus::passed && !loop_area.empty()) {
    Rational domain;
    for (std::size_t a = 0; a < loop_area.size(); ++a) { const Rational m = abs(loop_area[a]); if (loop_depth[a] % 2 == 0) domain += m; else domain -= m; }
    std::vector<Rational> terms;
    terms.reserve(3 * mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int e = 0; e < 3; ++e)
        if (!cancels[3 * t + e]) terms.push_back(integral_x_dy(edge_poly(t, e)));
    const Rational sum = balanced_sum(std::move(terms));
    fig.element_area_sum = sum;
    fig.domain_area = domain;
    fig.area_available = true;
    if (sum != domain)
      r.add("area_mismatch", "element areas sum to " + std::to_string(sum.get_d()) + " but the domain area is " +
                                 std::to_string(domain.get_d()));
  }
  if (figures) *figures = fig;
  return r;
}

}  // namespace bguard::verify
