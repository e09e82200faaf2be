// The gmsh MSH reader (io/import_msh): the exact Lagrange-to-Bezier map of
// every order, control points of small hand-made files with known answers,
// mixed orders, and the verdicts (with witnesses) the verifier gives them.
// The comparison with gmsh's own meshes and Jacobians is in test_msh_verify.py.
#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "io/import_msh.hpp"
#include "io/node_layout.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::io;

namespace {

Rational q(long a, long b) { return Rational(a) / b; }

/// B_{IJK}(la, lb, lc), exact.
Rational bernstein(int n, int I, int J, const Rational& la, const Rational& lb, const Rational& lc) {
  Rational v = binomial(n, I) * binomial(n - I, J);
  for (int k = 0; k < I; ++k) v *= la;
  for (int k = 0; k < J; ++k) v *= lb;
  for (int k = 0; k < n - I - J; ++k) v *= lc;
  return v;
}

}  // namespace

TEST(LagrangeToBezier, InvertsTheCollocationAtGmshsNodesExactlyForEveryOrder) {
  for (int n = 1; n <= kMaxGmshOrder; ++n) {
    const auto nodes = triangle_node_layout(n);
    const std::size_t N = nodes.size();
    const std::vector<Rational>& M = lagrange_to_bezier(n);
    ASSERT_EQ(M.size(), N * N);
    // A Bezier triangle with arbitrary (deterministic) control values, its
    // values at gmsh's nodes, and back: exactly the same values.
    std::vector<Rational> P(N), X(N, Rational(0));
    for (std::size_t q0 = 0; q0 < N; ++q0) P[q0] = q(long(q0 * 7 % 11) - 5, long(q0 % 4) + 1);
    for (std::size_t k = 0; k < N; ++k) {
      const Rational lb = q(nodes[k].i, n), lc = q(nodes[k].j, n), la = 1 - lb - lc;
      for (int I = n; I >= 0; --I)
        for (int J = n - I; J >= 0; --J) X[k] += bernstein(n, I, J, la, lb, lc) * P[bernstein_index(n, I, J)];
    }
    for (std::size_t s = 0; s < N; ++s) {
      Rational v;
      for (std::size_t k = 0; k < N; ++k) v += M[s * N + k] * X[k];
      EXPECT_EQ(v, P[s]) << "order " << n << " slot " << s;
    }
    // Corner rows are unit rows: corner control points are the corner nodes.
    for (int c = 0; c < 3; ++c) {
      const std::size_t slot = bernstein_slot(n, nodes[std::size_t(c)]);
      for (std::size_t k = 0; k < N; ++k) EXPECT_EQ(M[slot * N + k], Rational(k == std::size_t(c) ? 1 : 0));
    }
  }
}

namespace {

// One order-2 triangle (0,0), (2,0), (0,2) whose edge 0->1 bulges: its mid node
// is (1, -1/2), so the Bezier control point is 2 m - (a + b) / 2 = (1, -1).
// And an order-1 triangle sharing edge (2,0)-(0,2) with it, in MSH 2.2.
const char* kMixed22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$Nodes\n7\n1 0 0 0\n2 2 0 0\n3 0 2 0\n4 1 -0.5 0\n5 1 1 0\n6 0 1 0\n7 2 2 0\n$EndNodes\n"
    "$Elements\n3\n10 9 2 0 1 1 2 3 4 5 6\n11 2 2 0 1 2 7 3\n12 15 2 0 1 7\n$EndElements\n";

}  // namespace

TEST(ReadMsh, ControlPointsOfAnOrder2TriangleAndAnElevatedOrder1TriangleAreExact) {
  const MshImport in = parse_msh(kMixed22, "mixed.msh");
  EXPECT_EQ(in.version, "2.2");
  const Mesh<Rational>& m = in.mesh;
  ASSERT_EQ(m.degree, 2);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(in.element_tags, (std::vector<std::uint64_t>{10, 11}));
  EXPECT_EQ(in.element_orders, (std::vector<int>{2, 1}));
  EXPECT_EQ(in.skipped_points, 1u);
  EXPECT_EQ(in.nodes, 7u);
  EXPECT_EQ(m.control_point(0, 1, 1), (Vec2<Rational>{1, -1}));  // edge a->b: bulged
  EXPECT_EQ(m.control_point(0, 0, 1), (Vec2<Rational>{1, 1}));   // edge b->c: straight, the midpoint
  EXPECT_EQ(m.control_point(0, 1, 0), (Vec2<Rational>{0, 1}));   // edge c->a
  EXPECT_EQ(m.curved, (std::vector<std::uint8_t>{1, 0}));
  // The elevated linear triangle (2,0), (2,2), (0,2): control points at the midpoints.
  EXPECT_EQ(m.control_point(1, 2, 0), (Vec2<Rational>{2, 0}));
  EXPECT_EQ(m.control_point(1, 1, 1), (Vec2<Rational>{2, 1}));
  EXPECT_EQ(m.control_point(1, 0, 1), (Vec2<Rational>{1, 2}));
  EXPECT_EQ(in.vertex_tags, (std::vector<std::uint64_t>{1, 2, 3, 7}));
  // Both regular; the shared edge (2,0)-(0,2) has the same control points in both.
  const verify::VerifyReport r = verify::verify_regularity(m, {}, "not applicable");
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_EQ(r.check("continuity")->status, verify::CheckStatus::passed);
  EXPECT_EQ(r.check("partition")->status, verify::CheckStatus::not_applicable);
}

TEST(ReadMsh, AnOrder2TriangleWithANegativeCornerHasThatCornerAsWitness) {
  // (0,0), (2,0), (0,2) with the mid node of edge 0->1 at (1, 3/4): the map is
  // (2u, 2v + 3 u w), w = 1 - u - v, so det J = 2 (2 - 3u) = 4 - 6u: -2 at
  // corner b, (u, v) = (1, 0).
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 6 1 6\n2 1 0 6\n1\n2\n3\n4\n5\n6\n"
      "0 0 0\n2 0 0\n0 2 0\n1 0.75 0\n1 1 0\n0 1 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 9 1\n1 1 2 3 4 5 6\n$EndElements\n";
  const verify::VerifyReport r = verify::verify_regularity(parse_msh(text, "corner.msh").mesh, {}, "not applicable");
  ASSERT_EQ(r.elements.size(), 1u);
  const verify::ElementReport& e = r.elements[0];
  EXPECT_EQ(e.status, verify::ElementStatus::certified_irregular);
  ASSERT_TRUE(e.has_witness);
  EXPECT_EQ(e.witness, (std::array<Rational, 3>{0, 1, 0}));
  EXPECT_EQ(e.witness_value, Rational(-2));
  EXPECT_FALSE(r.certified());
}

TEST(ReadMsh, AnOrder3TriangleFoldedInsideByItsCentreNodeHasAnInteriorWitness) {
  // (0,0), (3,0), (0,3) with integer lattice nodes, the centre node moved
  // from (1,1) to (1,-2): the map is (3u, 3v - 81 u v w) (the centre's basis
  // function is 27 u v w), det J = 3 (3 - 81 u (w - v)) = 9 - 243 u (w - v).
  // Corners: 9 (the centre's basis has zero gradient there); (1/2, 0): -207/4.
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 10 1 10\n2 1 0 10\n1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n"
      "0 0 0\n3 0 0\n0 3 0\n1 0 0\n2 0 0\n2 1 0\n1 2 0\n0 2 0\n0 1 0\n1 -2 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 21 1\n7 1 2 3 4 5 6 7 8 9 10\n$EndElements\n";
  const MshImport in = parse_msh(text, "fold.msh");
  const verify::VerifyReport r = verify::verify_regularity(in.mesh, {}, "not applicable");
  const verify::ElementReport& e = r.elements[0];
  EXPECT_EQ(e.status, verify::ElementStatus::certified_irregular);
  ASSERT_TRUE(e.has_witness);
  const Rational u = e.witness[1], v = e.witness[2], w = e.witness[0];
  EXPECT_EQ(w + u + v, Rational(1));
  EXPECT_EQ(e.witness_value, 9 - 243 * u * (w - v));
  EXPECT_LT(e.witness_value, 0);
  // Not a corner: the fold is inside (corner values are 9).
  EXPECT_TRUE(u != 0 || v != 0);
  EXPECT_TRUE(u != 1 && v != 1);
}

TEST(ReadMsh, RefusesFilesThatAreNotMshOfLagrangeTriangles) {
  auto message = [](const std::string& text) {
    try {
      parse_msh(text, "bad.msh");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(""), "bad.msh: empty file: not a gmsh MSH file");
  EXPECT_EQ(message("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n0 0 0 0\n$EndNodes\n"),
            "bad.msh: no $Elements section");
  EXPECT_EQ(message("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n0 0 0 0\n$EndNodes\n$Elements\n0 0 0 0\n$EndElements\n"),
            "bad.msh: no triangle elements (gmsh types 2, 9, 21, 23, 25, 42-46): nothing to verify");
  EXPECT_EQ(message("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Comments\nabc\n"),
            "bad.msh: line 4: section $Comments has no $EndComments");
  EXPECT_EQ(message(std::string(kMixed22).replace(std::string(kMixed22).find("10 9 2"), 6, "10 20 2")),
            "bad.msh: line 16: element 10 (9-node incomplete (serendipity) triangle, type 20) is not supported: bguard "
            "verifies Lagrange triangles (gmsh types 2, 9, 21, 23, 25, 42-46; line and point elements are skipped)");
}
