// Issue 3 acceptance corpus at mesh level: good meshes accepted, bad meshes
// rejected for the asserted reason; plus the `bguard verify` command.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "core/curve_io.hpp"
#include "core/file_io.hpp"
#include "core/mesh_io.hpp"
#include "verify/mesh_edges.hpp"
#include "verify/synthetic_mesh.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::verify;

namespace {

InputCurve line(const char* id, CurveRole role, int x0, int y0, int x1, int y1) {
  InputCurve c;
  c.id = id;
  c.role = role;
  c.poles = {Vec2<Rational>(Rational(x0), Rational(y0)), Vec2<Rational>(Rational(x1), Rational(y1))};
  return c;
}

/// Tags every triangle edge lying on one of the given lines, parameter from a
/// per-curve affine function of the endpoints.
void tag(Mesh<Rational>& m, std::size_t curve, const std::function<bool(const Vec2<Rational>&)>& on,
         const std::function<Rational(const Vec2<Rational>&)>& param) {
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      auto [u, v] = edge_vertices(m.triangles[t], e);
      const auto &pu = m.vertices[u], &pv = m.vertices[v];
      if (on(pu) && on(pv)) m.curve_edges.push_back(CurveEdge{std::int64_t(t), e, std::int64_t(curve), param(pu), param(pv)});
    }
}

/// [0,2]^2, 2x2 squares, degree 3, with the interface y = 1 (curve 0 or 4).
struct Fixture {
  Mesh<Rational> mesh;
  CurveSet curves;
};

Fixture bbox_fixture() {
  Fixture f;
  f.mesh = synthetic_grid_mesh(2, 2, 3, Rational(0), false);
  f.curves.domain = DomainMode::bbox;
  f.curves.curves = {line("mid", CurveRole::interface, 0, 1, 2, 1)};
  tag(f.mesh, 0, [](auto& p) { return p.y == 1; }, [](auto& p) { return Rational(p.x / 2); });
  return f;
}

Fixture closed_fixture() {
  Fixture f;
  f.mesh = synthetic_grid_mesh(2, 2, 3, Rational(0), false);
  f.mesh.domain = DomainMode::closed;
  f.curves.domain = DomainMode::closed;
  f.curves.curves = {line("bottom", CurveRole::boundary, 0, 0, 2, 0), line("right", CurveRole::boundary, 2, 0, 2, 2),
                     line("top", CurveRole::boundary, 2, 2, 0, 2), line("left", CurveRole::boundary, 0, 2, 0, 0),
                     line("mid", CurveRole::interface, 0, 1, 2, 1)};
  tag(f.mesh, 0, [](auto& p) { return p.y == 0; }, [](auto& p) { return Rational(p.x / 2); });
  tag(f.mesh, 1, [](auto& p) { return p.x == 2; }, [](auto& p) { return Rational(p.y / 2); });
  tag(f.mesh, 2, [](auto& p) { return p.y == 2; }, [](auto& p) { return Rational((2 - p.x) / 2); });
  tag(f.mesh, 3, [](auto& p) { return p.x == 0; }, [](auto& p) { return Rational((2 - p.y) / 2); });
  tag(f.mesh, 4, [](auto& p) { return p.y == 1; }, [](auto& p) { return Rational(p.x / 2); });
  return f;
}

/// Positions (in the flat control point array) of edge e of triangle t.
std::vector<std::size_t> edge_slots(const Mesh<Rational>& m, std::size_t t, int e) {
  std::vector<std::size_t> s;
  for (std::size_t p : edge_positions(m.degree, e)) s.push_back(t * m.points_per_triangle() + p);
  return s;
}

}  // namespace

TEST(Corpus, GoodBboxMeshWithInterfaceCurve) {
  const Fixture f = bbox_fixture();
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_TRUE(r.partition.area_available);
  EXPECT_EQ(r.partition.domain_area, 4);
  EXPECT_EQ(r.degenerate_in_double, 0u);
  EXPECT_NEAR(r.elements[0].quality.min_scaled_jacobian, 1.0, 1e-12);
}

TEST(Corpus, GoodClosedMesh) {
  const Fixture f = closed_fixture();
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_TRUE(r.conforms_exactly);
  EXPECT_EQ(r.partition.boundary_loops, 1u);
  EXPECT_EQ(r.partition.element_area_sum, 4);
}

TEST(Corpus, GoodCurvedMeshWithDoubleCoordinates) {
  Fixture f;
  f.mesh = synthetic_grid_mesh(6, 9, 4, Rational(3, 4), true);
  f.curves.domain = DomainMode::bbox;
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_EQ(r.partition.element_area_sum, 54);
}

TEST(Corpus, ConformingEdgeMovedByOneUlpIsRejected) {
  Fixture f = bbox_fixture();
  // Move the second control point of every side on y = 1 by one ulp (in both
  // triangles, so continuity still holds and only conformance can see it).
  const Vec2<Rational> target = f.mesh.control_points[edge_slots(f.mesh, f.mesh.curve_edges[0].triangle,
                                                                 f.mesh.curve_edges[0].edge)[1]];
  const Rational moved = rational_from_double(std::nextafter(target.y.get_d(), 2.0));
  for (auto& p : f.mesh.control_points)
    if (p == target) p.y = moved;
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("conformance", "edge_not_on_curve")) << r.summary();
  EXPECT_TRUE(r.check("continuity")->passed()) << r.summary();
}

// Rounded conformance (meshes stored in doubles, conformance.hpp): the
// closed grid's curve edges have control points at thirds, which no double
// holds. Rounded to the nearest doubles the mesh is certified in rounded mode
// but not in exact mode, and one ulp off the nearest double is rejected.
TEST(Corpus, RoundedConformanceAcceptsTheNearestDoublesAndNothingElse) {
  Fixture f = closed_fixture();
  for (auto& p : f.mesh.control_points) p = {rational_from_double(nearest_double(p.x)), rational_from_double(nearest_double(p.y))};
  VerifyOptions rounded;
  rounded.conformance = ConformanceMode::rounded;
  const VerifyReport ok = verify_mesh(f.mesh, f.curves, rounded);
  EXPECT_TRUE(ok.certified()) << ok.summary();
  EXPECT_EQ(ok.conformance, ConformanceMode::rounded);
  EXPECT_NE(ok.summary().find("rounded conformance"), std::string::npos);
  EXPECT_NE(ok.to_json().find("\"conformance_mode\": \"rounded\""), std::string::npos);
  EXPECT_EQ(ok.partition.boundary_loops, 1u);
  EXPECT_EQ(ok.partition.element_area_sum, ok.partition.domain_area);
  EXPECT_FALSE(ok.conforms_exactly);  // the thirds were rounded

  const VerifyReport strict = verify_mesh(f.mesh, f.curves);
  EXPECT_FALSE(strict.certified());
  EXPECT_TRUE(strict.has("conformance", "edge_not_on_curve")) << strict.summary();
  EXPECT_TRUE(strict.check("continuity")->passed()) << strict.summary();

  // The exact (unrounded) mesh is not what rounded mode accepts either.
  const VerifyReport unrounded = verify_mesh(closed_fixture().mesh, f.curves, rounded);
  EXPECT_TRUE(unrounded.has("conformance", "edge_not_on_curve")) << unrounded.summary();

  // One ulp off the nearest double on the interface curve y = 1 (in both triangles).
  const auto& ce = f.mesh.curve_edges.back();
  ASSERT_EQ(ce.curve, 4);
  const Vec2<Rational> target = f.mesh.control_points[edge_slots(f.mesh, ce.triangle, ce.edge)[1]];
  ASSERT_FALSE(exact_double(closed_fixture().mesh.control_points[edge_slots(f.mesh, ce.triangle, ce.edge)[1]].x));
  const Rational moved = rational_from_double(std::nextafter(target.x.get_d(), 5.0));
  for (auto& p : f.mesh.control_points)
    if (p == target) p.x = moved;
  const VerifyReport off = verify_mesh(f.mesh, f.curves, rounded);
  EXPECT_FALSE(off.certified());
  EXPECT_TRUE(off.has("conformance", "edge_not_on_curve")) << off.summary();
  EXPECT_TRUE(off.check("continuity")->passed()) << off.summary();
}

TEST(Corpus, GapBetweenTwoElementsIsRejected) {
  Fixture f = bbox_fixture();
  // Bend one triangle's side of an interior edge: the two elements no longer meet.
  const auto& ce = f.mesh.curve_edges[0];
  const auto slots = edge_slots(f.mesh, ce.triangle, ce.edge);
  f.mesh.control_points[slots[1]].y += Rational(1, 10);
  f.mesh.control_points[slots[2]].y += Rational(1, 10);
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("continuity", "edge_mismatch")) << r.summary();
}

TEST(Corpus, CrackBetweenTwoElementsIsRejected) {
  Fixture f = bbox_fixture();
  // Same geometry, but triangle 0 gets its own copies of its vertices: a
  // topological gap, visible as boundary edges inside the rectangle.
  const std::int64_t base = std::int64_t(f.mesh.vertices.size());
  for (int c = 0; c < 3; ++c) f.mesh.vertices.push_back(f.mesh.vertices[f.mesh.triangles[0][c]]);
  f.mesh.triangles[0] = {base, base + 1, base + 2};
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("partition", "boundary_not_on_domain")) << r.summary();
}

TEST(Corpus, OverlappingDoubleCoverIsRejected) {
  Fixture f = bbox_fixture();
  // A second, topologically consistent copy of every element on its own vertices.
  Mesh<Rational>& m = f.mesh;
  const std::int64_t nv = std::int64_t(m.vertices.size());
  const std::size_t nt = m.triangles.size();
  const auto vertices = m.vertices;  // (inserting a vector's own range into it is undefined)
  m.vertices.insert(m.vertices.end(), vertices.begin(), vertices.end());
  for (std::size_t t = 0; t < nt; ++t) {
    auto tri = m.triangles[t];
    for (auto& v : tri) v += nv;
    m.triangles.push_back(tri);
    m.curved.push_back(0);
  }
  const std::size_t per = m.points_per_triangle();
  const auto points = m.control_points;
  m.control_points.insert(m.control_points.end(), points.begin(), points.begin() + std::ptrdiff_t(nt * per));
  const std::size_t ne = m.curve_edges.size();
  for (std::size_t k = 0; k < ne; ++k) {
    CurveEdge c = m.curve_edges[k];
    c.triangle += std::int64_t(nt);
    m.curve_edges.push_back(c);
  }
  const VerifyReport r = verify_mesh(m, f.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.check("regularity")->passed());
  EXPECT_TRUE(r.check("continuity")->passed());
  EXPECT_TRUE(r.has("partition", "boundary_coverage")) << r.summary();
  EXPECT_TRUE(r.has("conformance", "coverage")) << r.summary();
}

TEST(Corpus, MissingPieceOfACurveIsRejected) {
  Fixture f = closed_fixture();
  // Drop the tag of one piece of the bottom boundary curve.
  for (std::size_t k = 0; k < f.mesh.curve_edges.size(); ++k)
    if (f.mesh.curve_edges[k].curve == 0) {
      f.mesh.curve_edges.erase(f.mesh.curve_edges.begin() + std::ptrdiff_t(k));
      break;
    }
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("conformance", "coverage")) << r.summary();
  EXPECT_TRUE(r.has("partition", "boundary_not_on_domain")) << r.summary();
}

TEST(Corpus, ClockwiseBoundaryLoopIsRejected) {
  // The closed square meshed "from outside": all triangles reversed.
  Fixture f = closed_fixture();
  const std::size_t per = f.mesh.points_per_triangle();
  const int n = f.mesh.degree;
  for (std::size_t t = 0; t < f.mesh.triangles.size(); ++t) {
    std::swap(f.mesh.triangles[t][1], f.mesh.triangles[t][2]);
    std::vector<Vec2<Rational>> old(f.mesh.control_points.begin() + t * per, f.mesh.control_points.begin() + (t + 1) * per);
    for (int i = n; i >= 0; --i)
      for (int j = n - i; j >= 0; --j) f.mesh.control_points[t * per + bernstein_index(n, i, j)] = old[bernstein_index(n, i, n - i - j)];
  }
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("regularity", "irregular_element"));
}

TEST(Corpus, RationalElementWithNonPositiveWeightIsRejected) {
  Fixture f = bbox_fixture();
  f.mesh.weights.assign(f.mesh.control_points.size(), Rational(1));
  f.mesh.weights[4] = 0;  // interior control point (1,1,1) of triangle 0
  VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.has("regularity", "nonpositive_weight")) << r.summary();
  f.mesh.weights[4] = -1;
  r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.has("regularity", "nonpositive_weight")) << r.summary();
  f.mesh.weights[4] = 1;
  r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
}

TEST(Corpus, FoldedElementInAMeshIsRejected) {
  Fixture f = bbox_fixture();
  // Drag triangle 0's interior control point across its edge: corners stay
  // positive (they depend on edge points only), the interior folds.
  f.mesh.control_points[4] = {Rational(5), Rational(-3)};
  const VerifyReport r = verify_mesh(f.mesh, f.curves);
  EXPECT_TRUE(r.has("regularity", "irregular_element")) << r.summary();
  EXPECT_EQ(r.elements[0].status, ElementStatus::certified_irregular);
}

// --- the command ------------------------------------------------------------

namespace {
int run(const std::string& args) {
  const std::string cmd = std::string(BGUARD_BINARY) + " verify " + args + " 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(VerifyCommand, ExitCodesAndReport) {
  const auto dir = std::filesystem::temp_directory_path() / ("bguard_verify_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Fixture f = closed_fixture();
  const std::string mesh = (dir / "mesh.json").string(), curves = (dir / "curves.json").string();
  const std::string report = (dir / "report.json").string();
  write_file_atomically(mesh, mesh_to_json(f.mesh));
  write_file_atomically(curves, curves_to_json(f.curves));
  EXPECT_EQ(run(mesh + " --curves " + curves + " --report " + report), 0);
  const std::string rep = read_file(report);
  EXPECT_NE(rep.find("\"certified\": true"), std::string::npos);
  EXPECT_NE(rep.find("\"filter_calls\""), std::string::npos);

  Fixture bad = closed_fixture();
  bad.mesh.control_points[4] = {Rational(5), Rational(-3)};
  const std::string bad_mesh = (dir / "bad.json").string();
  write_file_atomically(bad_mesh, mesh_to_json(bad.mesh));
  EXPECT_EQ(run(bad_mesh + " --curves " + curves), 1);
  EXPECT_EQ(run(mesh), 2);                                         // missing --curves
  EXPECT_EQ(run(mesh + " --curves " + curves + " --bogus"), 2);
  EXPECT_EQ(run((dir / "nope.json").string() + " --curves " + curves), 5);
  write_file_atomically((dir / "broken.json").string(), "{\"format\": \"bguard-mesh\"");
  EXPECT_EQ(run((dir / "broken.json").string() + " --curves " + curves), 3);
  std::filesystem::remove_all(dir);
}

// Self-describing fixtures: {"expect": "certified" | "rejected", "reason":
// [check, code], "mesh": file, "curves": file} under tests/verify/fixtures.
TEST(VerifyFixtures, EveryFixtureGetsItsExpectedVerdict) {
  const std::filesystem::path dir = BGUARD_VERIFY_FIXTURES;
  std::size_t seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json" || entry.path().string().find(".case.") == std::string::npos) continue;
    const auto doc = nlohmann::json::parse(read_file(entry.path().string()));
    const Mesh<Rational> m = read_mesh((dir / doc["mesh"].get<std::string>()).string());
    const CurveSet c = read_curves((dir / doc["curves"].get<std::string>()).string());
    const VerifyReport r = verify_mesh(m, c);
    if (doc["expect"] == "certified") {
      EXPECT_TRUE(r.certified()) << entry.path() << "\n" << r.summary();
    } else {
      EXPECT_FALSE(r.certified()) << entry.path();
      EXPECT_TRUE(r.has(doc["reason"][0], doc["reason"][1])) << entry.path() << "\n" << r.summary();
    }
    ++seen;
  }
  EXPECT_GE(seen, 1u);
}
