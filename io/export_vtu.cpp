// VTK XML unstructured grid (.vtu, ASCII) writer: Bezier triangles (cell type
// 76) and Bezier curves (75) whose points are the mesh's control points, with
// HigherOrderDegrees and, for rational meshes, RationalWeights -- the map
// itself, not an approximation (docs/formats.md, "Export: VTK .vtu").
// --vtk-cells lagrange writes Lagrange cells (69, 68) with the map's values
// at the nodes instead (for readers without Bezier cells, such as meshio 5).
#include <ostream>

#include "core/file_io.hpp"
#include "io/export.hpp"

namespace bguard::io {

ExportSummary export_vtu(const std::string& path, const Mesh<Rational>& m, const ExportOptions& opt) {
  ExportSummary sum;
  sum.format = "vtu";
  sum.degree = m.degree;
  const int n = m.degree;
  check_exportable(m, opt.source, opt.curves);
  const NodeNumbering nn = number_nodes(m);
  const std::vector<LineElement> lines = collect_lines(m, nn);
  const bool bezier = opt.vtk_cells == VtkCells::bezier;
  const std::size_t L = nn.layout.size(), T = m.triangles.size(), N = nn.node_count();
  const std::size_t per = m.points_per_triangle();

  std::vector<Vec2<double>> xy;
  std::vector<double> w;
  if (bezier) {
    // Node g is a control point: the one at its lattice position (VTK's
    // point at (i/n, j/n) carries Bernstein exponents r^i s^j (1-r-s)^(n-i-j),
    // checked against vtkBezierTriangle in tests/io).
    sum.rational = is_rational(m);
    xy.resize(N);
    if (!m.weights.empty()) w.resize(N);
    for (std::size_t g = 0; g < N; ++g) {
      const std::size_t s =
          std::size_t(nn.node_triangle[g]) * per + bernstein_slot(n, nn.layout[nn.node_slot[g]]);
      xy[g] = convert<double>(m.control_points[s]);
      if (!w.empty()) w[g] = nearest_double(m.weights[s]);
    }
  } else {
    xy = lagrange_node_values(m, nn, opt, "VTK's Lagrange cells", sum);
  }
  auto line_nodes = [&](const LineElement& le) {
    std::vector<std::int64_t> ids;
    const std::size_t base = std::size_t(le.triangle) * L;
    ids.push_back(nn.element_nodes[base + std::size_t(le.edge)]);
    ids.push_back(nn.element_nodes[base + std::size_t((le.edge + 1) % 3)]);
    for (int k = 0; k + 1 < n; ++k) ids.push_back(nn.element_nodes[base + layout_edge_node(n, le.edge, k)]);
    return ids;
  };
  sum.nodes = N;
  sum.triangles = T;
  sum.lines = lines.size();
  const std::size_t C = T + lines.size();

  write_file_atomically(path, [&](std::ostream& os) {
    os << "<?xml version=\"1.0\"?>\n<!-- bguard export: degree " << n
       << (bezier ? ", Bezier cells (control points)" : ", Lagrange cells (values of the map)") << " -->\n"
          "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
          "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
       << N << "\" NumberOfCells=\"" << C << "\">\n";
    if (!w.empty()) {
      os << "<PointData RationalWeights=\"RationalWeights\">\n"
            "<DataArray type=\"Float64\" Name=\"RationalWeights\" format=\"ascii\">\n";
      for (double v : w) os << number_text(v) << '\n';
      os << "</DataArray>\n</PointData>\n";
    }
    os << "<CellData HigherOrderDegrees=\"HigherOrderDegrees\">\n"
          "<DataArray type=\"Int32\" Name=\"HigherOrderDegrees\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t t = 0; t < T; ++t) os << n << ' ' << n << " 0\n";
    for (std::size_t k = 0; k < lines.size(); ++k) os << n << " 0 0\n";
    os << "</DataArray>\n<DataArray type=\"Int64\" Name=\"triangle\" format=\"ascii\">\n";
    for (std::size_t t = 0; t < T; ++t) os << t << '\n';
    for (const LineElement& le : lines) os << le.triangle << '\n';
    os << "</DataArray>\n<DataArray type=\"Int64\" Name=\"curve\" format=\"ascii\">\n";
    for (std::size_t t = 0; t < T; ++t) os << "-1\n";
    for (const LineElement& le : lines) os << le.curve << '\n';
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"curved\" format=\"ascii\">\n";
    for (std::size_t t = 0; t < T; ++t) os << (t < m.curved.size() ? int(m.curved[t]) : 0) << '\n';
    for (std::size_t k = 0; k < lines.size(); ++k) os << "-1\n";
    os << "</DataArray>\n</CellData>\n";

    os << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : xy) {
      os << number_text(p.x) << ' ' << number_text(p.y) << " 0\n";
      if (!os) throw IoError(path + ": write failed");
    }
    os << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t t = 0; t < T; ++t) {
      for (std::size_t s = 0; s < L; ++s) os << (s ? " " : "") << nn.element_nodes[t * L + s];
      os << '\n';
      if (!os) throw IoError(path + ": write failed");
    }
    for (const LineElement& le : lines) {
      const auto ids = line_nodes(le);
      for (std::size_t k = 0; k < ids.size(); ++k) os << (k ? " " : "") << ids[k];
      os << '\n';
    }
    os << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    std::size_t offset = 0;
    for (std::size_t t = 0; t < T; ++t) os << (offset += L) << '\n';
    for (std::size_t k = 0; k < lines.size(); ++k) os << (offset += std::size_t(n) + 1) << '\n';
    os << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    const int tri = bezier ? kVtkBezierTriangle : kVtkLagrangeTriangle;
    const int cur = bezier ? kVtkBezierCurve : kVtkLagrangeCurve;
    for (std::size_t t = 0; t < T; ++t) os << tri << '\n';
    for (std::size_t k = 0; k < lines.size(); ++k) os << cur << '\n';
    os << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
  return sum;
}

}  // namespace bguard::io
