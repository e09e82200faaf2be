// bguard export: a bguard-mesh as gmsh MSH 4.1, VTK XML .vtu or SVG
// (docs/formats.md, "Export"; docs/cli.md, "bguard export").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "io/export_common.hpp"

namespace bguard::io {

enum class VtkCells { bezier, lagrange };

struct ExportOptions {
  std::string source;               ///< the mesh file, for messages
  const CurveSet* curves = nullptr; ///< the input curves: ids and roles name the groups; SVG draws them
  bool approximate = false;         ///< msh / Lagrange vtu of a rational mesh: interpolate, measure the error
  VtkCells vtk_cells = VtkCells::bezier;
  int iso = 0;                      ///< SVG: iso-parameter lines per direction and element (0: none)
  int samples = 16;                 ///< SVG: segments per sampled edge or iso-line
};

struct ExportSummary {
  std::string format;
  int degree = 1;
  std::size_t nodes = 0, triangles = 0, lines = 0;
  std::vector<std::string> groups;  ///< msh: "dim tag name" of every physical group
  bool rational = false;
  bool approximated = false;
  /// --approximate: max distance between the exact rational map and the
  /// written Lagrange element, in double arithmetic at the points of the
  /// barycentric grid of step 1/(4n) of every element (sampled, not a bound);
  /// curve_error: the same at the grid points on curve edges only.
  double max_error = 0, max_curve_error = 0;
  std::size_t error_samples = 0;
  double size = 0;                  ///< diagonal of the control points' bounding box
  std::size_t exact_segments = 0, sampled_segments = 0;  ///< SVG path segments
  std::string to_json() const;
  std::string one_line() const;     ///< the summary printed by the command
};

/// Each writes `path` atomically. Throws InputError (the mesh cannot be
/// written faithfully in that format: rational to msh without approximate,
/// degree above 10 for msh, inconsistent corners, unknown curves) or IoError.
ExportSummary export_msh(const std::string& path, const Mesh<Rational>& m, const ExportOptions& opt);
ExportSummary export_vtu(const std::string& path, const Mesh<Rational>& m, const ExportOptions& opt);
ExportSummary export_svg(const std::string& path, const Mesh<Rational>& m, const ExportOptions& opt);

/// Lagrange nodes: the map's values at every node (nearest doubles of the
/// exact values). For a rational mesh only with opt.approximate, and then the
/// measured interpolation error is stored in `summary`.
std::vector<Vec2<double>> lagrange_node_values(const Mesh<Rational>& m, const NodeNumbering& nn,
                                               const ExportOptions& opt, const char* format, ExportSummary& summary);

}  // namespace bguard::io
