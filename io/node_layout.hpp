// Node conventions of the two high-order formats bguard exports to
// (docs/formats.md, "Export"): gmsh's Lagrange triangles and lines (MSH 4.1)
// and VTK's Bezier / Lagrange triangles and curves (.vtu).
//
// Both formats order the nodes of a triangle of order n the same way, checked
// in tests/io against gmsh's getElementProperties and VTK's
// vtkBezierTriangle::GetParametricCoords for n = 1..10: the three corners
// (0,0), (1,0), (0,1); the n-1 inner nodes of edge 0->1, 1->2, 2->0, each in
// edge direction; then the inner nodes as a triangle of order n-3 in the same
// order (recursively; a single centre node when n-3 = 0).
#pragma once

#include <cstddef>
#include <vector>

#include "core/mesh.hpp"

namespace bguard::io {

/// A node of the order-n reference lattice: reference coordinates
/// (u, v) = (i/n, j/n), u toward corner b (gmsh / VTK vertex 1), v toward
/// corner c (vertex 2); corner a (vertex 0) is (0, 0).
struct LatticeNode {
  int i = 0, j = 0;
};

/// The (n+1)(n+2)/2 lattice nodes in gmsh's / VTK's node order (above).
std::vector<LatticeNode> triangle_node_layout(int n);

/// Position, in the layout, of the k-th inner node (k = 0..n-2) of triangle
/// edge e (0: a->b, 1: b->c, 2: c->a), counted in edge direction.
constexpr std::size_t layout_edge_node(int n, int e, int k) { return std::size_t(3 + e * (n - 1) + k); }

/// The Bezier control point that sits at lattice node p: Bernstein index
/// (n-i-j, i, j) in bguard's layout (i toward a counts the weight of a).
inline std::size_t bernstein_slot(int n, LatticeNode p) { return bernstein_index(n, n - p.i - p.j, p.i); }

/// Bernstein slots of the n+1 control points of triangle edge e, in edge
/// direction (a->b, b->c, c->a).
std::vector<std::size_t> edge_control_slots(int n, int e);

/// Highest order gmsh has triangle and line elements of (MSH types 2 ... 46).
constexpr int kMaxGmshOrder = 10;
/// gmsh element type of the Lagrange triangle / line of order n (1..10), 0 otherwise.
int gmsh_triangle_type(int n);
int gmsh_line_type(int n);

/// VTK cell types (vtkCellType.h).
constexpr int kVtkLagrangeCurve = 68, kVtkLagrangeTriangle = 69, kVtkBezierCurve = 75, kVtkBezierTriangle = 76;

}  // namespace bguard::io
