// What the three exporters share: the mesh's node numbering with shared
// corner and edge nodes, the line elements on curves and on the mesh
// boundary, exact evaluation of the Bezier map, and the checks that make an
// export faithful (docs/formats.md, "Export").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/errors.hpp"
#include "core/mesh.hpp"
#include "core/rational.hpp"
#include "io/node_layout.hpp"

namespace bguard::io {

/// Global node numbering of an order-n mesh in the layout of node_layout.hpp.
/// Corner nodes are the mesh vertices; the inner nodes of an edge are shared
/// by the triangles whose edge has exactly the same control points (and
/// weights) -- the C0 continuity `bguard verify` certifies --, inner nodes of
/// a triangle are its own. The same numbering serves nodes that are control
/// points (vtu, Bezier) and nodes that are values of the map (msh, Lagrange):
/// equal edge control points give equal edge values.
struct NodeNumbering {
  int degree = 1;
  std::vector<LatticeNode> layout;                ///< triangle_node_layout(degree)
  std::vector<std::int64_t> element_nodes;        ///< per triangle, layout.size() node ids (0-based)
  std::vector<std::int64_t> node_triangle;        ///< per node: a triangle that has it
  std::vector<std::uint32_t> node_slot;           ///< per node: its position in that triangle's layout
  std::vector<std::int64_t> edge_id;              ///< per triangle edge (3 t + e): shared edge id
  std::vector<std::uint32_t> edge_uses;           ///< per edge id: triangle edges that have it
  std::size_t node_count() const { return node_triangle.size(); }
};

NodeNumbering number_nodes(const Mesh<Rational>& m);

/// A line element: edge `edge` of triangle `triangle`, in that edge's
/// direction; `curve` is the input curve's position, or -1 for a mesh
/// boundary edge on no curve (the sides of a bbox-mode rectangle).
struct LineElement {
  std::int64_t triangle = 0;
  int edge = 0;
  std::int64_t curve = -1;
};

/// One line element per distinct (edge, curve) of the mesh's curve_edges
/// (an interface or feature edge tagged from both sides is written once, in
/// the direction of its first tag), then one per boundary edge (used by one
/// triangle) on no curve. Ordered by curve, then by first appearance.
std::vector<LineElement> collect_lines(const Mesh<Rational>& m, const NodeNumbering& nn);

/// Checks that every triangle's corner control points are its vertices
/// (otherwise corner nodes could not be shared) and, when `curves` is given,
/// that every tagged curve exists in it. Throws InputError naming `source`,
/// the triangle and the reason.
void check_exportable(const Mesh<Rational>& m, const std::string& source, const CurveSet* curves);

/// True iff the mesh has weights that are not all equal (a rational map).
bool is_rational(const Mesh<Rational>& m);

/// Exact values of the (rational) Bezier map at the lattice nodes of one
/// degree: the Bernstein values there are rationals with denominator n^n,
/// tabulated once (only the nonzero ones: an edge node sees its edge only).
class NodeEvaluator {
 public:
  explicit NodeEvaluator(int n);
  /// Triangle t's map at layout node `slot` (position in triangle_node_layout).
  Vec2<Rational> value(const Mesh<Rational>& m, std::size_t t, std::size_t slot) const;

 private:
  struct Term {
    std::size_t bernstein;
    Rational coefficient;
  };
  std::vector<std::vector<Term>> rows_;
};
/// Exact value at barycentric coordinates (la, lb, lc) (la + lb + lc = 1), de Casteljau.
Vec2<Rational> evaluate_exact(const Mesh<Rational>& m, std::size_t t, const Rational& lb, const Rational& lc);
/// The same in double arithmetic (for measured errors and sampled drawings).
Vec2<double> evaluate_double(const Mesh<Rational>& m, std::size_t t, double lb, double lc);

/// A curve piece: control points and weights (empty: polynomial).
struct CurvePiece {
  std::vector<Vec2<Rational>> points;
  std::vector<Rational> weights;
};

/// The lowest-degree control polygon of the same polynomial curve: undoes
/// degree elevation (core/bezier.hpp elevate_once) as long as that is exact.
std::vector<Vec2<Rational>> reduce_degree_exactly(std::vector<Vec2<Rational>> p);

/// The iso-parameter line lambda_f = c (f = 0, 1, 2: barycentric coordinate
/// of corner a, b, c) of triangle t, exactly, as a degree-n (rational when
/// the mesh is) curve s -> map(lambda) with lambda_f = c,
/// lambda_{f+1} = (1-c)(1-s), lambda_{f+2} = (1-c) s (indices mod 3).
CurvePiece iso_line(const Mesh<Rational>& m, std::size_t t, int f, const Rational& c);

/// Physical group / cell data naming of a curve (docs/formats.md, "Export").
std::string curve_group_name(std::int64_t curve, const CurveSet* curves);

/// A coordinate as the exporters write it: shortest round-trip decimal, and
/// 0 for -0 (gmsh and VTK readers need no sign of zero).
inline std::string number_text(double v) { return double_to_string(v == 0 ? 0.0 : v); }

/// Mesh bounding box of all control points (the map lies in their hull):
/// lower-left, upper-right, as doubles.
std::array<Vec2<double>, 2> control_bbox(const Mesh<Rational>& m);

}  // namespace bguard::io
