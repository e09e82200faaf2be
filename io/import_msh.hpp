// Reading gmsh MSH files (4.1 and 2.2, ASCII) of Lagrange triangles into an
// exact bguard mesh, for `bguard verify MESH.msh` (issue 14; docs/formats.md,
// "Import: gmsh MSH").
//
// The map of a gmsh Lagrange triangle of order n is the polynomial of degree
// n that takes node k's coordinates at node k's reference position (the
// order-n lattice, io/node_layout.hpp). Degree-n polynomials are the span of
// the degree-n Bernstein polynomials, so the same map has Bezier control
// points P = A^-1 X, A[k][q] = B_q(node k) (the Bernstein collocation matrix
// at gmsh's nodes, rational: entries are integers over n^n). A is inverted
// exactly once per order; every node's double is converted exactly to a
// rational; so the control points are exact rationals and a verdict on them
// is a verdict on exactly the map the file's nodes define.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh.hpp"

namespace bguard::io {

struct MshReadOptions {
  /// Files above this size are refused before they are read.
  std::uint64_t max_bytes = std::uint64_t(1) << 31;
};

struct MshImport {
  std::string version;                      ///< "4.1" or "2.2" (2.x)
  /// The triangles as Bezier triangles of the highest order in the file
  /// (lower orders degree-elevated, exactly); vertices are the corner nodes,
  /// domain bbox (the file carries no curves).
  Mesh<Rational> mesh;
  std::vector<std::uint64_t> element_tags;  ///< per triangle: the file's element tag
  std::vector<int> element_orders;          ///< per triangle: its order in the file
  std::vector<std::uint64_t> vertex_tags;   ///< per mesh vertex: the file's node tag
  std::size_t nodes = 0;                    ///< nodes in the file
  std::size_t skipped_lines = 0, skipped_points = 0;  ///< line / point elements (not verified)
};

/// Reads FILE. Throws InputError (file, line, element and reason) for a file
/// that is not MSH 4.1 / 2.2 ASCII of Lagrange triangles, IoError when it
/// cannot be read.
MshImport read_msh(const std::string& path, const MshReadOptions& opt = {});

/// The same from text (`name` for messages).
MshImport parse_msh(const std::string& text, const std::string& name);

/// Lagrange-to-Bezier map of order n (1..10): N x N rationals, row-major,
/// N = (n+1)(n+2)/2; control point at bguard slot q = sum_k M[q N + k] X_k,
/// X_k the k-th node in gmsh's order. Computed once per order (cached).
const std::vector<Rational>& lagrange_to_bezier(int n);

/// gmsh's element type name for messages ("quadrangle (type 3)", ...).
std::string msh_type_name(int type);

}  // namespace bguard::io
