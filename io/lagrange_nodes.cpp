// Lagrange nodes of the exported elements (msh, Lagrange vtu) and the
// export summary.
#include <algorithm>
#include <cmath>
#include <set>

#include "core/json_number.hpp"
#include "io/export.hpp"

namespace bguard::io {

namespace {

/// Value at barycentric (la, lb, lc) of the equispaced Lagrange basis function
/// of node (a, i, j) / n (Silvester's product form): it is 1 at its node and
/// 0 at every other node of the lattice.
double lagrange_basis(int n, LatticeNode p, double la, double lb, double lc) {
  const int a = n - p.i - p.j;
  double v = 1;
  for (int r = 0; r < a; ++r) v *= (n * la - r) / (r + 1);
  for (int r = 0; r < p.i; ++r) v *= (n * lb - r) / (r + 1);
  for (int r = 0; r < p.j; ++r) v *= (n * lc - r) / (r + 1);
  return v;
}

}  // namespace

std::vector<Vec2<double>> lagrange_node_values(const Mesh<Rational>& m, const NodeNumbering& nn,
                                               const ExportOptions& opt, const char* format, ExportSummary& summary) {
  summary.rational = is_rational(m);
  if (summary.rational && !opt.approximate)
    throw InputError(opt.source, -1, "",
                     std::string("the mesh is rational (RBG): ") + format +
                         " has no rational elements, so its Lagrange nodes cannot carry the map; "
                         "export --to vtu (Bezier cells with RationalWeights) carries it exactly, or pass "
                         "--approximate to interpolate it and measure the error");
  const NodeEvaluator eval(m.degree);
  std::vector<Vec2<double>> xy(nn.node_count());
  for (std::size_t g = 0; g < xy.size(); ++g)
    xy[g] = convert<double>(eval.value(m, std::size_t(nn.node_triangle[g]), nn.node_slot[g]));
  const auto box = control_bbox(m);
  summary.size = std::hypot(box[1].x - box[0].x, box[1].y - box[0].y);
  if (!summary.rational) return xy;

  // The interpolant of a rational map is not the map: measure the distance
  // on a grid finer than the nodes (step 1/(4n); the nodes themselves are
  // on it and contribute ~0) of every element.
  summary.approximated = true;
  const int n = m.degree, s = 4 * n;
  struct Sample {
    double lb, lc;
    bool on_edge[3];  // on edge a->b (lc = 0), b->c (la = 0), c->a (lb = 0)
    std::vector<double> phi;
  };
  std::vector<Sample> grid;
  for (int p = 0; p <= s; ++p)
    for (int q = 0; p + q <= s; ++q) {
      Sample g{double(p) / s, double(q) / s, {q == 0, p + q == s, p == 0}, {}};
      const double la = double(s - p - q) / s;
      for (const LatticeNode& node : nn.layout) g.phi.push_back(lagrange_basis(n, node, la, g.lb, g.lc));
      grid.push_back(std::move(g));
    }
  std::set<std::pair<std::int64_t, int>> curve_edge;
  for (const CurveEdge& ce : m.curve_edges) curve_edge.emplace(ce.triangle, ce.edge);
  const std::size_t L = nn.layout.size();
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (const Sample& g : grid) {
      Vec2<double> interp{0, 0};
      for (std::size_t k = 0; k < L; ++k) interp += g.phi[k] * xy[std::size_t(nn.element_nodes[t * L + k])];
      const Vec2<double> exact = evaluate_double(m, t, g.lb, g.lc);
      const double d = std::hypot(interp.x - exact.x, interp.y - exact.y);
      summary.max_error = std::max(summary.max_error, d);
      ++summary.error_samples;
      bool on_curve = false;
      for (int e = 0; e < 3; ++e) on_curve |= g.on_edge[e] && curve_edge.count({std::int64_t(t), e}) > 0;
      if (on_curve) summary.max_curve_error = std::max(summary.max_curve_error, d);
    }
  return xy;
}

std::string ExportSummary::to_json() const {
  std::string out = "{\"format\": \"bguard-export\", \"version\": 1, \"to\": \"" + format +
                    "\", \"degree\": " + std::to_string(degree) + ", \"nodes\": " + std::to_string(nodes) +
                    ", \"triangles\": " + std::to_string(triangles) + ", \"lines\": " + std::to_string(lines) +
                    ", \"rational\": " + (rational ? "true" : "false") +
                    ", \"approximated\": " + (approximated ? "true" : "false");
  if (approximated) {
    out += ", \"max_error\": ";
    append_number(out, max_error);
    out += ", \"max_curve_error\": ";
    append_number(out, max_curve_error);
    out += ", \"relative_error\": ";
    append_number(out, size > 0 ? max_error / size : 0.0);
    out += ", \"error_samples\": " + std::to_string(error_samples) +
           ", \"error_measure\": \"max distance between the exact rational map and the written Lagrange element, "
           "double arithmetic, barycentric grid of step 1/(4n) per element (sampled, not a bound)\"";
  }
  if (format == "svg")
    out += ", \"exact_segments\": " + std::to_string(exact_segments) +
           ", \"sampled_segments\": " + std::to_string(sampled_segments);
  out += ", \"groups\": [";
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (i) out += ", ";
    out += '"';
    for (char c : groups[i]) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    out += '"';
  }
  out += "]}\n";
  return out;
}

std::string ExportSummary::one_line() const {
  char buf[512];
  std::string s = format + ", degree " + std::to_string(degree) + ": " + std::to_string(nodes) + " nodes, " +
                  std::to_string(triangles) + " triangles, " + std::to_string(lines) + " line elements";
  if (format == "msh") s += ", " + std::to_string(groups.size()) + " physical groups";
  if (format == "svg") {
    s += ", " + std::to_string(exact_segments) + " exact path segments, " + std::to_string(sampled_segments) +
         " sampled";
  }
  if (approximated) {
    std::snprintf(buf, sizeof buf,
                  "; rational map interpolated: max error %.3g (%.3g of the mesh size %.3g), on curve edges %.3g, "
                  "measured at %zu grid points (step 1/(4n) per element, double arithmetic; sampled, not a bound)",
                  max_error, size > 0 ? max_error / size : 0.0, size, max_curve_error, error_samples);
    s += buf;
  } else if (rational) {
    s += "; rational map carried exactly (RationalWeights)";
  }
  return s;
}

}  // namespace bguard::io
