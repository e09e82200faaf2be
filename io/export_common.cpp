#include "io/export_common.hpp"

#include "core/bezier.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

namespace bguard::io {

namespace {

/// Identity of a triangle edge for node sharing: its end vertices and its
/// exact control points (and weights), in the direction from the smaller
/// vertex id (the lexicographically smaller polygon when both ends agree).
struct EdgeKey {
  std::int64_t v0 = 0, v1 = 0;
  std::vector<Rational> data;
  friend bool operator<(const EdgeKey& a, const EdgeKey& b) {
    if (a.v0 != b.v0) return a.v0 < b.v0;
    if (a.v1 != b.v1) return a.v1 < b.v1;
    return std::lexicographical_compare(a.data.begin(), a.data.end(), b.data.begin(), b.data.end());
  }
};

/// The key of triangle t's edge e and whether the key runs against the edge.
std::pair<EdgeKey, bool> edge_key(const Mesh<Rational>& m, std::size_t t, int e) {
  const int n = m.degree;
  const std::size_t per = m.points_per_triangle();
  const auto slots = edge_control_slots(n, e);
  auto polygon = [&](bool reversed) {
    std::vector<Rational> d;
    d.reserve(slots.size() * 3);
    for (std::size_t k = 0; k < slots.size(); ++k) {
      const std::size_t s = t * per + slots[reversed ? slots.size() - 1 - k : k];
      d.push_back(m.control_points[s].x);
      d.push_back(m.control_points[s].y);
      if (!m.weights.empty()) d.push_back(m.weights[s]);
    }
    return d;
  };
  const std::int64_t a = m.triangles[t][std::size_t(e)], b = m.triangles[t][std::size_t((e + 1) % 3)];
  EdgeKey fwd{a, b, polygon(false)};
  EdgeKey rev{b, a, polygon(true)};
  if (a < b || (a == b && !(rev < fwd))) return {std::move(fwd), false};
  return {std::move(rev), true};
}

}  // namespace

NodeNumbering number_nodes(const Mesh<Rational>& m) {
  NodeNumbering nn;
  const int n = m.degree;
  nn.degree = n;
  nn.layout = triangle_node_layout(n);
  const std::size_t T = m.triangles.size(), L = nn.layout.size();
  nn.element_nodes.assign(T * L, -1);
  nn.edge_id.assign(T * 3, -1);

  std::map<EdgeKey, std::int64_t> edges;
  std::vector<bool> edge_reversed(T * 3, false);
  for (std::size_t t = 0; t < T; ++t)
    for (int e = 0; e < 3; ++e) {
      auto [key, reversed] = edge_key(m, t, e);
      const auto [it, fresh] = edges.emplace(std::move(key), std::int64_t(edges.size()));
      if (fresh) nn.edge_uses.push_back(0);
      nn.edge_id[3 * t + std::size_t(e)] = it->second;
      ++nn.edge_uses[std::size_t(it->second)];
      edge_reversed[3 * t + std::size_t(e)] = reversed;
    }

  std::vector<std::int64_t> corner_node(m.vertices.size(), -1);
  const std::size_t inner = n > 1 ? std::size_t(n - 1) : 0;
  std::vector<std::int64_t> edge_nodes(edges.size() * inner, -1);
  auto fresh_node = [&](std::size_t t, std::size_t s) {
    nn.node_triangle.push_back(std::int64_t(t));
    nn.node_slot.push_back(std::uint32_t(s));
    return std::int64_t(nn.node_triangle.size() - 1);
  };
  for (std::size_t t = 0; t < T; ++t)
    for (std::size_t s = 0; s < L; ++s) {
      std::int64_t* slot = nullptr;
      if (s < 3) {
        slot = &corner_node[std::size_t(m.triangles[t][s])];
      } else if (s < 3 + 3 * inner) {
        const std::size_t e = (s - 3) / inner, k = (s - 3) % inner;
        const std::size_t id = std::size_t(nn.edge_id[3 * t + e]);
        slot = &edge_nodes[id * inner + (edge_reversed[3 * t + e] ? inner - 1 - k : k)];
      }
      if (slot && *slot < 0) *slot = fresh_node(t, s);
      nn.element_nodes[t * L + s] = slot ? *slot : fresh_node(t, s);
    }
  return nn;
}

std::vector<LineElement> collect_lines(const Mesh<Rational>& m, const NodeNumbering& nn) {
  std::vector<LineElement> lines;
  std::map<std::pair<std::int64_t, std::int64_t>, bool> seen;  // (edge id, curve)
  std::vector<bool> on_curve(nn.edge_uses.size(), false);
  for (const CurveEdge& ce : m.curve_edges) {
    const std::int64_t id = nn.edge_id[3 * std::size_t(ce.triangle) + std::size_t(ce.edge)];
    on_curve[std::size_t(id)] = true;
    if (seen.emplace(std::make_pair(id, ce.curve), true).second) lines.push_back({ce.triangle, ce.edge, ce.curve});
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const LineElement& a, const LineElement& b) { return a.curve < b.curve; });
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const std::size_t id = std::size_t(nn.edge_id[3 * t + std::size_t(e)]);
      if (nn.edge_uses[id] == 1 && !on_curve[id]) lines.push_back({std::int64_t(t), e, -1});
    }
  return lines;
}

void check_exportable(const Mesh<Rational>& m, const std::string& source, const CurveSet* curves) {
  const std::size_t per = m.points_per_triangle();
  const std::size_t corner_slot[3] = {bernstein_index(m.degree, m.degree, 0), bernstein_index(m.degree, 0, m.degree),
                                      bernstein_index(m.degree, 0, 0)};
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (m.control_points[t * per + corner_slot[c]] != m.vertices[std::size_t(m.triangles[t][std::size_t(c)])])
        throw InputError(source, -1, "",
                         "triangle " + std::to_string(t) + ": corner control point " + std::to_string(c) +
                             " is not vertex " + std::to_string(m.triangles[t][std::size_t(c)]) +
                             " (corner nodes could not be shared)");
  if (!m.weights.empty())
    for (std::size_t i = 0; i < m.weights.size(); ++i)
      if (sgn(m.weights[i]) <= 0)
        throw InputError(source, -1, "",
                         "triangle " + std::to_string(i / per) + ": weight " + std::to_string(i % per) +
                             " is not positive");
  if (curves)
    for (const CurveEdge& ce : m.curve_edges)
      if (ce.curve >= std::int64_t(curves->curves.size()))
        throw InputError(source, -1, "",
                         "curve edge of triangle " + std::to_string(ce.triangle) + " is tagged with curve " +
                             std::to_string(ce.curve) + ", but " + curves->source + " has " +
                             std::to_string(curves->curves.size()) + " curves");
}

bool is_rational(const Mesh<Rational>& m) {
  for (const Rational& w : m.weights)
    if (w != m.weights.front()) return true;
  return false;
}

NodeEvaluator::NodeEvaluator(int n) {
  // B_{IJK}(la, lb, lc) at (la, lb, lc) = (n-i-j, i, j) / n equals
  // n! / (I! J! K!) (n-i-j)^I i^J j^K / n^n.
  const auto layout = triangle_node_layout(n);
  mpz_class nn;
  mpz_ui_pow_ui(nn.get_mpz_t(), unsigned(n), unsigned(n));
  std::vector<mpz_class> fact(std::size_t(n) + 1, 1);
  for (int k = 1; k <= n; ++k) fact[std::size_t(k)] = fact[std::size_t(k - 1)] * k;
  auto power = [](long base, int e) {
    mpz_class r;
    mpz_ui_pow_ui(r.get_mpz_t(), static_cast<unsigned long>(base), static_cast<unsigned long>(e));
    return r;
  };
  for (const LatticeNode& p : layout) {
    std::vector<Term> row;
    const int a = n - p.i - p.j;
    for (int I = n; I >= 0; --I)
      for (int J = n - I; J >= 0; --J) {
        const int K = n - I - J;
        // 0^0 = 1; a zero base with a positive exponent vanishes.
        if ((a == 0 && I > 0) || (p.i == 0 && J > 0) || (p.j == 0 && K > 0)) continue;
        mpz_class num = fact[std::size_t(n)] / (fact[std::size_t(I)] * fact[std::size_t(J)] * fact[std::size_t(K)]);
        num *= power(a, I) * power(p.i, J) * power(p.j, K);
        Rational c(num, nn);
        c.canonicalize();
        row.push_back({bernstein_index(n, I, J), std::move(c)});
      }
    rows_.push_back(std::move(row));
  }
}

Vec2<Rational> NodeEvaluator::value(const Mesh<Rational>& m, std::size_t t, std::size_t slot) const {
  const std::size_t base = t * m.points_per_triangle();
  Vec2<Rational> sum{Rational(0), Rational(0)};
  if (m.weights.empty()) {
    for (const Term& term : rows_[slot]) sum += term.coefficient * m.control_points[base + term.bernstein];
    return sum;
  }
  Rational wsum = 0;
  for (const Term& term : rows_[slot]) {
    const Rational cw = term.coefficient * m.weights[base + term.bernstein];
    sum += cw * m.control_points[base + term.bernstein];
    wsum += cw;
  }
  return sum / wsum;
}

namespace {
template <class FT, class Get>
std::array<FT, 3> de_casteljau(int n, const FT& lb, const FT& lc, Get homogeneous) {
  const FT la = FT(1) - lb - lc;
  std::vector<std::array<FT, 3>> cur(triangle_point_count(n)), next;
  for (std::size_t s = 0; s < cur.size(); ++s) cur[s] = homogeneous(s);
  for (int d = n; d > 0; --d) {
    next.assign(triangle_point_count(d - 1), {FT(0), FT(0), FT(0)});
    for (int i = d - 1; i >= 0; --i)
      for (int j = d - 1 - i; j >= 0; --j)
        for (int c = 0; c < 3; ++c)
          next[bernstein_index(d - 1, i, j)][std::size_t(c)] =
              la * cur[bernstein_index(d, i + 1, j)][std::size_t(c)] +
              lb * cur[bernstein_index(d, i, j + 1)][std::size_t(c)] + lc * cur[bernstein_index(d, i, j)][std::size_t(c)];
    cur.swap(next);
  }
  return cur[0];
}
}  // namespace

Vec2<Rational> evaluate_exact(const Mesh<Rational>& m, std::size_t t, const Rational& lb, const Rational& lc) {
  const std::size_t base = t * m.points_per_triangle();
  const auto h = de_casteljau<Rational>(m.degree, lb, lc, [&](std::size_t s) {
    const Rational w = m.weights.empty() ? Rational(1) : m.weights[base + s];
    return std::array<Rational, 3>{w * m.control_points[base + s].x, w * m.control_points[base + s].y, w};
  });
  return {h[0] / h[2], h[1] / h[2]};
}

Vec2<double> evaluate_double(const Mesh<Rational>& m, std::size_t t, double lb, double lc) {
  const std::size_t base = t * m.points_per_triangle();
  const auto h = de_casteljau<double>(m.degree, lb, lc, [&](std::size_t s) {
    const double w = m.weights.empty() ? 1.0 : nearest_double(m.weights[base + s]);
    return std::array<double, 3>{w * nearest_double(m.control_points[base + s].x),
                                 w * nearest_double(m.control_points[base + s].y), w};
  });
  return {h[0] / h[2], h[1] / h[2]};
}

Poly<Rational> reduce_degree_exactly(Poly<Rational> p) {
  // Elevation gives e_i = (i/d) c_{i-1} + (1 - i/d) c_i (i = 1..d-1) with
  // e_0 = c_0, e_d = c_{d-1}: solve the first d-1 equations forward and
  // accept c when the last one holds exactly.
  while (p.size() > 2) {
    const int d = int(p.size()) - 1;
    Poly<Rational> c(static_cast<std::size_t>(d));
    c[0] = p[0];
    for (int i = 1; i < d; ++i) {
      const Rational a = Rational(i) / d;  // canonical (mpq_class(i, d) is not)
      c[std::size_t(i)] = (p[std::size_t(i)] - a * c[std::size_t(i - 1)]) / (Rational(1) - a);
    }
    if (c[std::size_t(d - 1)] != p[std::size_t(d)]) break;
    p = std::move(c);
  }
  return p;
}

CurvePiece iso_line(const Mesh<Rational>& m, std::size_t t, int f, const Rational& c) {
  // With lambda_f = c and the other two (1-c)(1-s), (1-c) s, the Bernstein
  // expansion regroups into sum_m C(n,m) c^(n-m) (1-c)^m R_m(s), R_m of
  // degree m over the net's points of exponent n-m at corner f; each R_m is
  // elevated to degree n and summed, in homogeneous form.
  const int n = m.degree;
  const std::size_t base = t * m.points_per_triangle();
  const bool rational = !m.weights.empty();
  Poly<Rational> hx(std::size_t(n) + 1, {Rational(0), Rational(0)});
  std::vector<Rational> hw(std::size_t(n) + 1, Rational(0));
  for (int mm = 0; mm <= n; ++mm) {
    Poly<Rational> r_xy, r_w;  // homogeneous (w x, w y) and (w, 0)
    for (int k = 0; k <= mm; ++k) {
      int ex[3];
      ex[f] = n - mm;
      ex[(f + 1) % 3] = mm - k;
      ex[(f + 2) % 3] = k;
      const std::size_t s = base + bernstein_index(n, ex[0], ex[1]);
      const Rational w = rational ? m.weights[s] : Rational(1);
      r_xy.push_back(w * m.control_points[s]);
      r_w.push_back({w, Rational(0)});
    }
    Rational coef = binomial(n, mm);
    Rational cp = 1, cq = 1;
    const Rational one_minus = Rational(1) - c;
    for (int k = 0; k < n - mm; ++k) cp *= c;
    for (int k = 0; k < mm; ++k) cq *= one_minus;
    coef *= cp * cq;
    if (sgn(coef) == 0) continue;
    r_xy = elevate_to(std::move(r_xy), std::size_t(n));
    r_w = elevate_to(std::move(r_w), std::size_t(n));
    for (int k = 0; k <= n; ++k) {
      hx[std::size_t(k)] += coef * r_xy[std::size_t(k)];
      hw[std::size_t(k)] += coef * r_w[std::size_t(k)].x;
    }
  }
  CurvePiece p;
  for (int k = 0; k <= n; ++k) p.points.push_back(hx[std::size_t(k)] / hw[std::size_t(k)]);
  if (rational) p.weights = hw;
  return p;
}

std::string curve_group_name(std::int64_t curve, const CurveSet* curves) {
  if (curve < 0) return "mesh_boundary";
  std::string name = "curve_" + std::to_string(curve);
  if (curves && std::size_t(curve) < curves->curves.size()) {
    const std::string& id = curves->curves[std::size_t(curve)].id;
    if (!id.empty() && id != std::to_string(curve)) {
      name += ':';
      // Names are quoted in MSH and live in XML attributes elsewhere: keep
      // printable characters other than quotes, angle brackets and ampersands.
      for (char ch : id)
        name += (static_cast<unsigned char>(ch) < 0x20 || ch == '"' || ch == '<' || ch == '>' || ch == '&' || ch == 0x7f)
                    ? '_'
                    : ch;
    }
  }
  return name;
}

std::array<Vec2<double>, 2> control_bbox(const Mesh<Rational>& m) {
  const double inf = std::numeric_limits<double>::infinity();
  std::array<Vec2<double>, 2> box{Vec2<double>{inf, inf}, Vec2<double>{-inf, -inf}};
  for (const auto& p : m.control_points) {
    const double x = nearest_double(p.x), y = nearest_double(p.y);
    box[0].x = std::min(box[0].x, x);
    box[0].y = std::min(box[0].y, y);
    box[1].x = std::max(box[1].x, x);
    box[1].y = std::max(box[1].y, y);
  }
  if (m.control_points.empty()) box = {Vec2<double>{0, 0}, Vec2<double>{1, 1}};
  return box;
}

}  // namespace bguard::io
