// bguard export's library (io/): node conventions, shared node numbering,
// line elements, exact node values, iso-lines, degree reduction and the
// three writers on small hand-made meshes with known answers. The
// round trips through gmsh, VTK and meshio themselves are in
// test_export_clients.py.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/bezier.hpp"
#include "core/file_io.hpp"
#include "io/export.hpp"

using namespace bguard;
using namespace bguard::io;

namespace {

namespace fs = std::filesystem;

/// The canonical a/b (mpq_class(a, b) is not canonicalised).
Rational q(long a, long b) { return Rational(a) / b; }

/// Deterministic small rationals (a fixed LCG; no randomness between runs).
struct Numbers {
  std::uint64_t state = 12345;
  Rational next(int lo, int hi, int den) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const int span = hi - lo + 1;
    return q(lo * den + int((state >> 33) % std::uint64_t(span * den)), den);
  }
};

/// One triangle of degree n with corners (0,0), (1,0), (0,1) and the other
/// control points perturbed; weights in [1/2, 2] when `rational`.
Mesh<Rational> random_triangle(int n, bool rational, std::uint64_t seed = 7) {
  Numbers r;
  r.state = seed;
  Mesh<Rational> m;
  m.degree = n;
  m.vertices = {{Rational(0), Rational(0)}, {Rational(1), Rational(0)}, {Rational(0), Rational(1)}};
  m.triangles = {{0, 1, 2}};
  m.control_points.resize(m.points_per_triangle());
  for (int I = n; I >= 0; --I)
    for (int J = n - I; J >= 0; --J) {
      const int K = n - I - J;
      Vec2<Rational> p = q(J, n) * m.vertices[1] + q(K, n) * m.vertices[2];
      if (I != n && J != n && K != n) p += Vec2<Rational>(r.next(-1, 0, 40) + q(1, 80), r.next(-1, 0, 40));
      m.control_points[bernstein_index(n, I, J)] = p;
    }
  if (rational) {
    m.weights.resize(m.points_per_triangle());
    for (std::size_t s = 0; s < m.weights.size(); ++s) m.weights[s] = r.next(0, 1, 16) + q(1, 2);
    for (int c : {0, 1, 2}) {
      const std::size_t corner[3] = {bernstein_index(n, n, 0), bernstein_index(n, 0, n), bernstein_index(n, 0, 0)};
      m.weights[corner[c]] = 1;
    }
  }
  m.curved = {1};
  return m;
}

/// The unit square as two triangles (0,1,2), (0,2,3) with the identity map
/// at degree n: every control point is its lattice point, so the shared
/// diagonal's control points agree (C0).
Mesh<Rational> square(int n) {
  Mesh<Rational> m;
  m.degree = n;
  m.domain = DomainMode::bbox;
  m.rectangle = {Vec2<Rational>(Rational(0), Rational(0)), Vec2<Rational>(Rational(1), Rational(1))};
  m.vertices = {{Rational(0), Rational(0)}, {Rational(1), Rational(0)}, {Rational(1), Rational(1)}, {Rational(0), Rational(1)}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& tri : m.triangles)
    for (int I = n; I >= 0; --I)
      for (int J = n - I; J >= 0; --J) {
        const int K = n - I - J;
        m.control_points.push_back(q(I, n) * m.vertices[std::size_t(tri[0])] +
                                   q(J, n) * m.vertices[std::size_t(tri[1])] +
                                   q(K, n) * m.vertices[std::size_t(tri[2])]);
      }
  m.curved = {0, 0};
  return m;
}

std::string slurp(const fs::path& p) { return read_file(p.string()); }

struct TempDir {
  fs::path dir = fs::temp_directory_path() / ("bguard_io_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
};

}  // namespace

TEST(NodeLayout, CubicAndQuarticAreGmshsOrder) {
  // As printed by gmsh 4.15's getElementProperties (local coordinates times n).
  const std::vector<std::pair<int, int>> cubic = {{0, 0}, {3, 0}, {0, 3}, {1, 0}, {2, 0},
                                                  {2, 1}, {1, 2}, {0, 2}, {0, 1}, {1, 1}};
  const std::vector<std::pair<int, int>> quartic = {{0, 0}, {4, 0}, {0, 4}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {2, 2},
                                                    {1, 3}, {0, 3}, {0, 2}, {0, 1}, {1, 1}, {2, 1}, {1, 2}};
  for (const auto& [n, want] : {std::pair{3, cubic}, std::pair{4, quartic}}) {
    const auto got = triangle_node_layout(n);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].i, want[k].first) << "n " << n << " node " << k;
      EXPECT_EQ(got[k].j, want[k].second) << "n " << n << " node " << k;
    }
  }
}

TEST(NodeLayout, EveryLatticeNodeOnceAndEdgeNodesInEdgeDirection) {
  for (int n = 1; n <= 14; ++n) {
    const auto nodes = triangle_node_layout(n);
    ASSERT_EQ(nodes.size(), triangle_point_count(n));
    std::set<std::pair<int, int>> seen;
    for (const auto& p : nodes) {
      EXPECT_TRUE(p.i >= 0 && p.j >= 0 && p.i + p.j <= n);
      EXPECT_TRUE(seen.emplace(p.i, p.j).second) << "n " << n << " repeats (" << p.i << ", " << p.j << ")";
    }
    for (int k = 0; k + 1 < n; ++k) {
      const auto e0 = nodes[layout_edge_node(n, 0, k)], e1 = nodes[layout_edge_node(n, 1, k)],
                 e2 = nodes[layout_edge_node(n, 2, k)];
      EXPECT_TRUE(e0.i == k + 1 && e0.j == 0);
      EXPECT_TRUE(e1.i == n - k - 1 && e1.j == k + 1);
      EXPECT_TRUE(e2.i == 0 && e2.j == n - k - 1);
    }
  }
}

TEST(NodeLayout, GmshElementTypes) {
  const int tri[] = {2, 9, 21, 23, 25, 42, 43, 44, 45, 46}, line[] = {1, 8, 26, 27, 28, 62, 63, 64, 65, 66};
  for (int n = 1; n <= 10; ++n) {
    EXPECT_EQ(gmsh_triangle_type(n), tri[n - 1]);
    EXPECT_EQ(gmsh_line_type(n), line[n - 1]);
  }
  EXPECT_EQ(gmsh_triangle_type(11), 0);
  EXPECT_EQ(gmsh_line_type(0), 0);
}

TEST(NodeEvaluator, ClosedFormEqualsDeCasteljauAtEveryNode) {
  for (bool rational : {false, true})
    for (int n = 1; n <= 10; ++n) {
      const Mesh<Rational> m = random_triangle(n, rational, std::uint64_t(n) * 31 + rational);
      const NodeEvaluator eval(n);
      const auto nodes = triangle_node_layout(n);
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        const Vec2<Rational> want = evaluate_exact(m, 0, q(nodes[k].i, n), q(nodes[k].j, n));
        EXPECT_EQ(eval.value(m, 0, k), want) << "n " << n << " node " << k << (rational ? " rational" : "");
      }
      // Corners are the corner control points.
      EXPECT_EQ(eval.value(m, 0, 1), m.vertices[1]);
    }
}

TEST(Numbering, SharesCornersAndTheEdgesOfC0Neighbours) {
  Mesh<Rational> m = square(3);
  NodeNumbering nn = number_nodes(m);
  // 4 corners, 5 edges with 2 inner nodes, 2 triangles with 1 inner node.
  EXPECT_EQ(nn.node_count(), 4u + 5u * 2u + 2u);
  // The diagonal (triangle 0 edge 2, c->a, and triangle 1 edge 0, a->b) in
  // opposite directions: node k of one is node 1-k of the other.
  const std::size_t L = nn.layout.size();
  EXPECT_EQ(nn.element_nodes[0 * L + layout_edge_node(3, 2, 0)], nn.element_nodes[1 * L + layout_edge_node(3, 0, 1)]);
  EXPECT_EQ(nn.element_nodes[0 * L + layout_edge_node(3, 2, 1)], nn.element_nodes[1 * L + layout_edge_node(3, 0, 0)]);
  EXPECT_EQ(nn.edge_uses[std::size_t(nn.edge_id[2])], 2u);
  // Moving one diagonal control point in one triangle only breaks C0: the
  // edges are no longer shared, and neither are their nodes.
  m.control_points[bernstein_index(3, 1, 0)] += Vec2<Rational>(q(1, 100), Rational(0));
  nn = number_nodes(m);
  EXPECT_EQ(nn.node_count(), 4u + 6u * 2u + 2u);
}

TEST(Lines, ACurveEdgeTaggedFromBothSidesIsOneLineAndTheRestOfTheBoundaryIsMeshBoundary) {
  Mesh<Rational> m = square(2);
  m.curve_edges = {CurveEdge{0, 2, 0, Rational(1), Rational(0)}, CurveEdge{1, 0, 0, Rational(0), Rational(1)},
                   CurveEdge{1, 1, 1, Rational(0), Rational(1)}};
  const NodeNumbering nn = number_nodes(m);
  const auto lines = collect_lines(m, nn);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].curve, 0);
  EXPECT_EQ(lines[0].triangle, 0);  // the direction of the first tag
  EXPECT_EQ(lines[0].edge, 2);
  EXPECT_EQ(lines[1].curve, 1);
  for (std::size_t k = 2; k < 5; ++k) EXPECT_EQ(lines[k].curve, -1);
}

TEST(IsoLine, LiesExactlyOnTheMap) {
  for (bool rational : {false, true})
    for (int n : {1, 2, 4}) {
      const Mesh<Rational> m = random_triangle(n, rational, 99 + std::uint64_t(n));
      for (int f = 0; f < 3; ++f) {
        const Rational c(2, 7), s(3, 5);
        const CurvePiece p = iso_line(m, 0, f, c);
        ASSERT_EQ(p.points.size(), std::size_t(n) + 1);
        // Evaluate the iso-line at s (homogeneous de Casteljau) ...
        Poly<Rational> hxy;
        Poly<Rational> hw;
        for (std::size_t k = 0; k < p.points.size(); ++k) {
          const Rational w = p.weights.empty() ? Rational(1) : p.weights[k];
          hxy.push_back(w * p.points[k]);
          hw.push_back({w, Rational(0)});
        }
        const Vec2<Rational> got = evaluate(hxy, s) / evaluate(hw, s).x;
        // ... and the map at lambda_f = c, lambda_{f+1} = (1-c)(1-s), lambda_{f+2} = (1-c) s.
        Rational l[3];
        l[f] = c;
        l[(f + 1) % 3] = (1 - c) * (1 - s);
        l[(f + 2) % 3] = (1 - c) * s;
        EXPECT_EQ(got, evaluate_exact(m, 0, l[1], l[2])) << "n " << n << " f " << f;
      }
    }
}

TEST(ReduceDegree, UndoesElevationAndNothingElse) {
  const Poly<Rational> cubic = {{Rational(0), Rational(0)}, {Rational(1), Rational(2)}, {Rational(3), Rational(-1)},
                                {Rational(4), q(1, 3)}};
  EXPECT_EQ(reduce_degree_exactly(elevate_to(cubic, 7)), cubic);
  Poly<Rational> quartic = elevate_to(cubic, 4);
  quartic[2].y += q(1, 1000);
  EXPECT_EQ(reduce_degree_exactly(quartic).size(), 5u);
  const Poly<Rational> line = {{Rational(0), Rational(0)}, {Rational(5), Rational(1)}};
  EXPECT_EQ(reduce_degree_exactly(elevate_to(line, 5)), line);
}

TEST(Msh, TwoLinearTrianglesFileText) {
  TempDir tmp;
  Mesh<Rational> m = square(1);
  m.curve_edges = {CurveEdge{0, 0, 0, Rational(0), Rational(1)}};
  CurveSet curves;
  curves.source = "square.json";
  curves.curves.resize(1);
  curves.curves[0].id = "bottom";
  ExportOptions opt;
  opt.source = "square.mesh.json";
  opt.curves = &curves;
  const fs::path out = tmp.dir / "square.msh";
  const ExportSummary s = export_msh(out.string(), m, opt);
  EXPECT_EQ(s.nodes, 4u);
  EXPECT_EQ(s.lines, 4u);
  // Physical tags: curve 0 -> 1, roles after the 1 curve: boundary 2,
  // mesh_boundary 5; curve entity 1, mesh boundary entity 2.
  EXPECT_EQ(slurp(out),
            "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
            "$PhysicalNames\n4\n2 1 \"domain\"\n1 1 \"curve_0:bottom\"\n1 2 \"boundary\"\n1 5 \"mesh_boundary\"\n"
            "$EndPhysicalNames\n"
            "$Entities\n0 2 1 0\n"
            "1 0 0 0 1 0 0 2 1 2 0\n"
            "2 0 0 0 1 1 0 1 5 0\n"
            "1 0 0 0 1 1 0 1 1 0\n"
            "$EndEntities\n"
            "$Nodes\n2 4 1 4\n"
            "1 1 0 2\n1\n2\n0 0 0\n1 0 0\n"
            "1 2 0 2\n3\n4\n1 1 0\n0 1 0\n"
            "$EndNodes\n"
            "$Elements\n3 6 1 6\n"
            "1 1 1 1\n3 1 2\n"
            "1 2 1 3\n4 2 3\n5 3 4\n6 4 1\n"
            "2 1 2 2\n1 1 2 3\n2 1 3 4\n"
            "$EndElements\n");
}

TEST(Msh, RationalMeshesAreRefusedUnlessApproximated) {
  TempDir tmp;
  const Mesh<Rational> m = random_triangle(3, true);
  ExportOptions opt;
  opt.source = "r.mesh.json";
  const fs::path out = tmp.dir / "r.msh";
  try {
    export_msh(out.string(), m, opt);
    FAIL() << "a rational mesh was exported to msh";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.mesh.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rational"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--approximate"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(out));
  opt.approximate = true;
  ExportSummary s = export_msh(out.string(), m, opt);
  EXPECT_TRUE(s.approximated);
  EXPECT_EQ(s.error_samples, triangle_point_count(12));
  // A known answer: the linear triangle (0,0), (1,0), (0,1) with weights
  // (1, 2, 1) maps lambda to (2 lb, lc) / (1 + lb); its interpolant is
  // (lb, lc). The distance is sqrt(2) lb (1 - lb) / (1 + lb) on edge b->c,
  // largest on the grid of step 1/4 at lb = 1/2: sqrt(2)/6; on edge a->b
  // (the curve edge here) lb (1 - lb) / (1 + lb), largest 1/6.
  Mesh<Rational> lin = random_triangle(1, false);
  lin.weights = {Rational(1), Rational(2), Rational(1)};  // slots a, b, c
  lin.curve_edges = {CurveEdge{0, 0, 0, Rational(0), Rational(1)}};
  s = export_msh(out.string(), lin, opt);
  EXPECT_NEAR(s.max_error, std::sqrt(2.0) / 6, 1e-15);
  EXPECT_NEAR(s.max_curve_error, 1.0 / 6, 1e-15);
  EXPECT_EQ(s.error_samples, 15u);
  // Unit weights everywhere: polynomial, nothing to approximate.
  Mesh<Rational> p = m;
  for (auto& w : p.weights) w = 1;
  const ExportSummary q = export_msh(out.string(), p, ExportOptions{});
  EXPECT_FALSE(q.rational);
  EXPECT_FALSE(q.approximated);
}

TEST(Msh, DegreeAboveTenAndMovedCornersAreRefused) {
  TempDir tmp;
  const fs::path out = tmp.dir / "x.msh";
  EXPECT_THROW(export_msh(out.string(), random_triangle(11, false), ExportOptions{}), InputError);
  Mesh<Rational> m = random_triangle(2, false);
  m.vertices[1].x += q(1, 3);
  try {
    export_msh(out.string(), m, ExportOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 0: corner control point 1 is not vertex 1"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(Vtu, ControlPointsWeightsAndCells) {
  TempDir tmp;
  const Mesh<Rational> m = random_triangle(2, true, 5);
  const fs::path out = tmp.dir / "r.vtu";
  const ExportSummary s = export_vtu(out.string(), m, ExportOptions{});
  EXPECT_EQ(s.nodes, 6u);
  EXPECT_EQ(s.lines, 3u);  // all three edges are mesh boundary
  const std::string text = slurp(out);
  EXPECT_NE(text.find("<PointData RationalWeights=\"RationalWeights\">"), std::string::npos);
  EXPECT_NE(text.find("<CellData HigherOrderDegrees=\"HigherOrderDegrees\">"), std::string::npos);
  // Points in VTK order: corners, then the edge a->b's middle control point (1,1,0).
  std::ostringstream first;
  const Vec2<double> mid = convert<double>(m.control_points[bernstein_index(2, 1, 1)]);
  first << "0 0 0\n1 0 0\n0 1 0\n" << double_to_string(mid.x) << ' ' << double_to_string(mid.y) << " 0\n";
  EXPECT_NE(text.find(first.str()), std::string::npos) << text;
  EXPECT_NE(text.find("\n76\n75\n75\n75\n"), std::string::npos);
  // Lagrange cells need the approximation for a rational map.
  ExportOptions lag;
  lag.vtk_cells = VtkCells::lagrange;
  EXPECT_THROW(export_vtu(out.string(), m, lag), InputError);
}

TEST(Svg, ExactSegmentsWhereTheDegreeAllows) {
  TempDir tmp;
  const fs::path out = tmp.dir / "m.svg";
  // Identity map at degree 3: every edge reduces to a straight line.
  ExportSummary s = export_svg(out.string(), square(3), ExportOptions{});
  EXPECT_EQ(s.exact_segments, 6u);
  EXPECT_EQ(s.sampled_segments, 0u);
  EXPECT_EQ(slurp(out).find(" C "), std::string::npos);
  // A genuinely cubic triangle: C segments, exact; degree 5: sampled.
  s = export_svg(out.string(), random_triangle(3, false), ExportOptions{});
  EXPECT_EQ(s.exact_segments, 3u);
  EXPECT_NE(slurp(out).find(" C "), std::string::npos);
  ExportOptions iso;
  iso.iso = 4;
  s = export_svg(out.string(), random_triangle(5, false), iso);
  EXPECT_EQ(s.exact_segments, 0u);
  EXPECT_EQ(s.sampled_segments, 3u + 3u * 3u);  // 3 edges and 3 iso-lines per direction
  // Rational pieces are sampled.
  s = export_svg(out.string(), random_triangle(2, true), ExportOptions{});
  EXPECT_EQ(s.sampled_segments, 3u);
}
