// The output data model: a curved triangle mesh of degree n in Bézier form
// (docs/formats.md, "bguard-mesh v1").
//
// Control point layout (per triangle, (n+1)(n+2)/2 points): Bernstein index
// (i, j, k), i+j+k = n, with i counting toward corner a, j toward b, k toward c;
// listed for i from n down to 0 and, within that, for j from n-i down to 0.
// So the first point is a = (n,0,0) and the last is c = (0,0,n).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "core/curve_set.hpp"
#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

/// Number of control points of a degree-n Bézier triangle.
constexpr std::size_t triangle_point_count(int n) { return std::size_t(n + 1) * std::size_t(n + 2) / 2; }

/// Position of Bernstein index (i, j, n-i-j) in the documented layout.
constexpr std::size_t bernstein_index(int n, int i, int j) {
  return std::size_t(n - i) * std::size_t(n - i + 1) / 2 + std::size_t(n - i - j);
}

/// A triangle edge that lies on an input curve. Edge 0 is a->b, 1 is b->c, 2 is c->a.
/// The edge's control points (in edge direction) equal those of input curve
/// `curve` restricted to [t0, t1] (reversed when t0 > t1), degree-elevated to n.
struct CurveEdge {
  std::int64_t triangle = 0;
  int edge = 0;
  std::int64_t curve = 0;
  Rational t0, t1;
};

template <class FT>
struct Mesh {
  int degree = 1;
  DomainMode domain = DomainMode::bbox;     ///< closed or bbox (never auto in a mesh)
  std::array<Vec2<FT>, 2> rectangle{};     ///< bbox mode: lower-left, upper-right corner
  std::vector<Vec2<FT>> vertices;
  std::vector<std::array<std::int64_t, 3>> triangles;  ///< corner ids, counter-clockwise
  std::vector<Vec2<FT>> control_points;    ///< flat: triangle t owns [t*m, (t+1)*m), m = triangle_point_count
  std::vector<FT> weights;                 ///< same layout; empty for polynomial meshes
  std::vector<CurveEdge> curve_edges;
  std::vector<std::uint8_t> curved;        ///< per triangle: 1 for a guarding (curved) element

  std::size_t points_per_triangle() const { return triangle_point_count(degree); }
  const Vec2<FT>& control_point(std::size_t t, int i, int j) const {
    return control_points[t * points_per_triangle() + bernstein_index(degree, i, j)];
  }
};

/// The exact copy of a mesh (every double is the rational it denotes).
template <class FT>
Mesh<Rational> exact_copy(const Mesh<FT>& m) {
  if constexpr (std::is_same_v<FT, Rational>) {
    return m;
  } else {
    Mesh<Rational> e;
    e.degree = m.degree;
    e.domain = m.domain;
    e.rectangle = {convert<Rational>(m.rectangle[0]), convert<Rational>(m.rectangle[1])};
    e.triangles = m.triangles;
    e.curve_edges = m.curve_edges;
    e.curved = m.curved;
    for (const auto& v : m.vertices) e.vertices.push_back(convert<Rational>(v));
    for (const auto& v : m.control_points) e.control_points.push_back(convert<Rational>(v));
    for (const auto& w : m.weights) e.weights.push_back(number_cast<Rational>(w));
    return e;
  }
}

}  // namespace bguard
