#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/mesh_io.hpp"

using namespace bguard;

TEST(MeshIO, LayoutIndexIsTheDocumentedOrder) {
  // n = 2: (2,0,0) (1,1,0) (1,0,1) (0,2,0) (0,1,1) (0,0,2)
  EXPECT_EQ(bernstein_index(2, 2, 0), 0u);
  EXPECT_EQ(bernstein_index(2, 1, 1), 1u);
  EXPECT_EQ(bernstein_index(2, 1, 0), 2u);
  EXPECT_EQ(bernstein_index(2, 0, 2), 3u);
  EXPECT_EQ(bernstein_index(2, 0, 1), 4u);
  EXPECT_EQ(bernstein_index(2, 0, 0), 5u);
  EXPECT_EQ(triangle_point_count(10), 66u);
}

TEST(MeshIO, ExactAndDoubleRoundTrip) {
  Mesh<Rational> m;
  m.degree = 1;
  m.domain = DomainMode::bbox;
  m.rectangle = {Vec2<Rational>(Rational(-1), Rational(-1)), Vec2<Rational>(Rational(2), Rational(1, 3))};
  m.vertices = {{Rational(0), Rational(0)}, {Rational(1), Rational(0)}, {Rational(0), Rational(1, 3)}};
  m.triangles = {{0, 1, 2}};
  m.control_points = {m.vertices[0], m.vertices[1], m.vertices[2]};
  m.curved = {1};
  m.curve_edges = {CurveEdge{0, 0, 3, Rational(1, 2), Rational(1, 4)}};
  const Mesh<Rational> back = parse_mesh(mesh_to_json(m, "{\"backend\": \"exact\"}"), "m.json");
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.control_points, m.control_points);
  EXPECT_EQ(back.rectangle[1].y, Rational(1, 3));
  ASSERT_EQ(back.curve_edges.size(), 1u);
  EXPECT_EQ(back.curve_edges[0].t1, Rational(1, 4));
  EXPECT_EQ(back.curved, m.curved);

  Mesh<double> d;
  d.degree = 1;
  d.vertices = {{0.1, 0.2}, {1e-300, 0.0}, {0.0, 1.0 / 3.0}};
  d.triangles = {{0, 1, 2}};
  d.control_points = d.vertices;
  const Mesh<Rational> dback = parse_mesh(mesh_to_json(d), "d.json");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(dback.vertices[i].x, rational_from_double(d.vertices[i].x));
    EXPECT_EQ(dback.vertices[i].y, rational_from_double(d.vertices[i].y));
  }
}

TEST(MeshIO, AtomicWriteLeavesNoPartialFile) {
  const std::string dir = std::filesystem::temp_directory_path() / "bguard_atomic_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/x.json";
  write_file_atomically(path, "hello");
  EXPECT_EQ(read_file(path), "hello");
  EXPECT_THROW(write_file_atomically("/nonexistent/dir/x.json", "a"), IoError);
  std::filesystem::remove_all(dir);
}
