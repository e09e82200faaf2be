// Rational meshes (RBG 2022) in the verifier: conformance of rational curve
// edges (Möbius and common-factor identities, the canonical unit-end-weight
// form in rounded mode) and the exact orientation of nested rational loops.
//
// The meshes are built by hand from the quarter circle
//   arc_0: poles (1,0), (1,1), (0,1), weights 1, 1, 2   (x^2 + y^2 = 1)
// and its rotations by multiples of 90 degrees, at mesh degree 3.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/rational_bezier.hpp"
#include "verify/conformance.hpp"
#include "verify/mesh_edges.hpp"
#include "verify/partition.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::verify;

namespace {

constexpr int kDeg = 3;

Vec2<Rational> V(long x, long y) { return {Rational(x), Rational(y)}; }
Vec2<Rational> rot(const Vec2<Rational>& p, int k) {  // by k * 90 degrees
  Vec2<Rational> q = p;
  for (int i = 0; i < k; ++i) q = {Rational(-q.y), q.x};
  return q;
}

InputCurve arc(int k) {
  InputCurve c;
  c.id = "arc" + std::to_string(k);
  c.role = CurveRole::boundary;
  c.poles = {rot(V(1, 0), k), rot(V(1, 1), k), rot(V(0, 1), k)};
  c.weights = {Rational(1), Rational(1), Rational(2)};
  return c;
}

InputCurve segment(const std::string& id, const Vec2<Rational>& a, const Vec2<Rational>& b) {
  InputCurve c;
  c.id = id;
  c.role = CurveRole::boundary;
  c.poles = {a, b};
  return c;
}

/// The canonical degree-3 piece of arc k on [t0, t1].
RationalPoly<Rational> arc_piece(int k, const Rational& t0, const Rational& t1) {
  return unit_end_weight_form(elevate_to(restrict_to(homogeneous(arc(k)), t0, t1), kDeg - 1));
}

/// A closed-mode degree-3 mesh built from corner triangles: straight sides
/// are linear with unit weights unless set_edge gave the directed side (or its
/// reverse) a rational control polygon; the interior point (1,1,1) is the
/// corners' centroid with weight 1.
struct Builder {
  std::vector<Vec2<Rational>> vertices;
  std::vector<std::array<std::int64_t, 3>> triangles;
  std::map<std::pair<std::int64_t, std::int64_t>, RationalPoly<Rational>> edges;
  CurveSet curves;
  std::vector<CurveEdge> tags;

  std::int64_t vertex(const Vec2<Rational>& p) {
    vertices.push_back(p);
    return std::int64_t(vertices.size()) - 1;
  }
  void triangle(std::int64_t a, std::int64_t b, std::int64_t c) { triangles.push_back({a, b, c}); }
  void set_edge(std::int64_t u, std::int64_t v, RationalPoly<Rational> p) { edges[{u, v}] = std::move(p); }
  /// Tags the (unique) triangle side running u -> v with curve [t0, t1].
  void tag(std::int64_t u, std::int64_t v, std::int64_t curve, const Rational& t0, const Rational& t1) {
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (int e = 0; e < 3; ++e)
        if (edge_vertices(triangles[t], e) == std::make_pair(u, v)) {
          tags.push_back(CurveEdge{std::int64_t(t), e, curve, t0, t1});
          return;
        }
    ADD_FAILURE() << "no side " << u << " -> " << v;
  }

  Mesh<Rational> mesh() const {
    Mesh<Rational> m;
    m.degree = kDeg;
    m.domain = DomainMode::closed;
    m.vertices = vertices;
    m.triangles = triangles;
    m.curve_edges = tags;
    const std::size_t per = m.points_per_triangle();
    m.control_points.resize(per * triangles.size());
    m.weights.assign(per * triangles.size(), Rational(1));
    m.curved.assign(triangles.size(), 0);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const auto& tri = triangles[t];
      for (int e = 0; e < 3; ++e) {
        auto [u, v] = edge_vertices(tri, e);
        const auto pos = edge_positions(kDeg, e);
        RationalPoly<Rational> p;
        if (auto it = edges.find({u, v}); it != edges.end()) {
          p = it->second;
        } else if (auto jt = edges.find({v, u}); jt != edges.end()) {
          p.p.assign(jt->second.p.rbegin(), jt->second.p.rend());
          p.w.assign(jt->second.w.rbegin(), jt->second.w.rend());
        } else {
          for (int s = 0; s <= kDeg; ++s) {
            p.p.push_back(vertices[u] + Rational(s) / kDeg * (vertices[v] - vertices[u]));
            p.w.push_back(Rational(1));
          }
        }
        if (edges.count({u, v}) || edges.count({v, u})) m.curved[t] = 1;
        for (int s = 0; s <= kDeg; ++s) {
          m.control_points[t * per + pos[s]] = p.p[s];
          m.weights[t * per + pos[s]] = p.w[s];
        }
      }
      m.control_points[t * per + bernstein_index(kDeg, 1, 1)] =
          (vertices[tri[0]] + vertices[tri[1]] + vertices[tri[2]]) / Rational(3);
    }
    return m;
  }
};

/// The quarter disk: triangle (1,0), (0,1), (0,0), edge 0 the arc.
struct QuarterDisk {
  Builder b;
  QuarterDisk() {
    const auto a = b.vertex(V(1, 0)), c1 = b.vertex(V(0, 1)), o = b.vertex(V(0, 0));
    b.triangle(a, c1, o);
    b.set_edge(a, c1, arc_piece(0, Rational(0), Rational(1)));
    b.curves.domain = DomainMode::closed;
    b.curves.curves = {arc(0), segment("left", V(0, 1), V(0, 0)), segment("bottom", V(0, 0), V(1, 0))};
    b.tag(a, c1, 0, Rational(0), Rational(1));
    b.tag(c1, o, 1, Rational(0), Rational(1));
    b.tag(o, a, 2, Rational(0), Rational(1));
  }
};

/// Slots (flat indices) of edge e of triangle t.
std::vector<std::size_t> slots(const Mesh<Rational>& m, std::size_t t, int e) {
  std::vector<std::size_t> s;
  for (std::size_t p : edge_positions(m.degree, e)) s.push_back(t * m.points_per_triangle() + p);
  return s;
}

void set_edge(Mesh<Rational>& m, std::size_t t, int e, const Poly<Rational>& p, const std::vector<Rational>& w) {
  const auto sl = slots(m, t, e);
  for (std::size_t s = 0; s < sl.size(); ++s) {
    m.control_points[sl[s]] = p[s];
    m.weights[sl[s]] = w[s];
  }
}

Mesh<Rational> rounded(Mesh<Rational> m) {
  for (auto& p : m.control_points) p = {rational_from_double(nearest_double(p.x)), rational_from_double(nearest_double(p.y))};
  for (auto& w : m.weights) w = rational_from_double(nearest_double(w));
  return m;
}

VerifyOptions rounded_mode() {
  VerifyOptions o;
  o.conformance = ConformanceMode::rounded;
  return o;
}

/// True iff a finding names curve_edges[k].
bool has_edge_finding(const CheckResult& c, std::size_t k) {
  for (const Finding& f : c.findings)
    if (f.message.rfind("curve_edges[" + std::to_string(k) + "]", 0) == 0) return true;
  return false;
}

std::string conformance_message(const VerifyReport& r) {
  const CheckResult* c = r.check("conformance");
  return c && !c->findings.empty() ? c->findings.front().message : std::string();
}

/// The annulus between the square [-2,2]^2 (boundary curves side0..3, each
/// tagged on two edges) and the unit circle (arc0..3, a hole: traversed
/// clockwise by the mesh, each arc reversed, [1, 0]). 12 triangles.
Builder annulus() {
  Builder b;
  std::int64_t C[4], M[4], S[4];
  for (int k = 0; k < 4; ++k) C[k] = b.vertex(rot(V(1, 0), k));
  for (int k = 0; k < 4; ++k) M[k] = b.vertex(rot(V(2, 0), k));
  for (int k = 0; k < 4; ++k) S[k] = b.vertex(rot(V(2, 2), k));
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    b.triangle(C[k], S[k], C[k1]);  // edge 2: C[k1] -> C[k], the arc reversed
    b.triangle(C[k], M[k], S[k]);
    b.triangle(C[k1], S[k], M[k1]);
    b.set_edge(C[k1], C[k], arc_piece(k, Rational(1), Rational(0)));
  }
  b.curves.domain = DomainMode::closed;
  for (int k = 0; k < 4; ++k) b.curves.curves.push_back(arc(k));
  for (int k = 0; k < 4; ++k) b.curves.curves.push_back(segment("side" + std::to_string(k), rot(V(2, -2), k), rot(V(2, 2), k)));
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4, km = (k + 3) % 4;
    b.tag(C[k1], C[k], k, Rational(1), Rational(0));
    b.tag(S[km], M[k], 4 + k, Rational(0), Rational(1, 2));
    b.tag(M[k], S[k], 4 + k, Rational(1, 2), Rational(1));
  }
  return b;
}

/// The square [-2,2]^2 (two triangles, sides tagged [0, 1]) overlaid with the
/// unit disk (four quarter disks, arcs forward, counter-clockwise): both loops
/// counter-clockwise, so the circle, nested in the square, is a hole loop
/// with the wrong orientation. Every element is regular and every edge conforms.
Builder square_over_disk() {
  Builder b;
  std::int64_t S[4], C[4];
  for (int k = 0; k < 4; ++k) S[k] = b.vertex(rot(V(2, 2), k));
  for (int k = 0; k < 4; ++k) C[k] = b.vertex(rot(V(1, 0), k));
  const std::int64_t o = b.vertex(V(0, 0));
  b.triangle(S[3], S[0], S[1]);
  b.triangle(S[3], S[1], S[2]);
  for (int k = 0; k < 4; ++k) {
    b.triangle(C[k], C[(k + 1) % 4], o);
    b.set_edge(C[k], C[(k + 1) % 4], arc_piece(k, Rational(0), Rational(1)));
  }
  b.curves.domain = DomainMode::closed;
  for (int k = 0; k < 4; ++k) b.curves.curves.push_back(arc(k));
  for (int k = 0; k < 4; ++k) b.curves.curves.push_back(segment("side" + std::to_string(k), rot(V(2, -2), k), rot(V(2, 2), k)));
  for (int k = 0; k < 4; ++k) {
    b.tag(C[k], C[(k + 1) % 4], k, Rational(0), Rational(1));
    b.tag(S[(k + 3) % 4], S[k], 4 + k, Rational(0), Rational(1));
  }
  return b;
}

}  // namespace

// The unit-end-weight form of arc_0 by hand: f(t) = 2 (1 - t) + t, so the
// degree-3 weights are (2, 5/3, 2, 2) / 2 and the points (1,0), (1,4/5),
// (1/3,1), (0,1).
TEST(RationalConformance, UnitEndWeightFormOfAQuarterArcIsCertifiedExactly) {
  const RationalPoly<Rational> u = arc_piece(0, Rational(0), Rational(1));
  ASSERT_EQ(u.degree(), 3u);
  EXPECT_EQ(u.w, (std::vector<Rational>{Rational(1), Rational(5, 6), Rational(1), Rational(1)}));
  EXPECT_EQ(u.p, (Poly<Rational>{V(1, 0), {Rational(1), Rational(4, 5)}, {Rational(1, 3), Rational(1)}, V(0, 1)}));

  const QuarterDisk q;
  const Mesh<Rational> m = q.b.mesh();
  const VerifyReport r = verify_mesh(m, q.b.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_TRUE(r.conforms_exactly);
  EXPECT_EQ(r.partition.boundary_loops, 1u);
  EXPECT_EQ(r.check("partition")->status, CheckStatus::passed);
  EXPECT_FALSE(r.partition.area_available);  // rational: no exact area
}

// Representations with end weights other than 1 are accepted on the arc edge
// itself; but its corner weights are shared with the straight edges, which
// then become rational parametrisations of their lines that are not the
// input's (this is why bguard writes the unit-end-weight form).
TEST(RationalConformance, MobiusImagesAndOtherCommonFactorsAreAcceptedInExactMode) {
  const QuarterDisk q;
  const HomogeneousCurve c = homogeneous(arc(0));
  // Only the straight edges whose corner weight is not 1 fail (and hence
  // their curves' coverage); the arc edge curve_edges[0] is accepted.
  auto only_straight_edges_fail = [&](const Mesh<Rational>& m, std::size_t straight_failures) {
    const CheckResult cr = check_conformance(m, q.b.curves);
    EXPECT_EQ(cr.finding_count, 2 * straight_failures);
    std::size_t not_on_curve = 0;
    for (const Finding& f : cr.findings) {
      EXPECT_EQ(f.message.find("curve_edges[0]"), std::string::npos) << f.message;
      EXPECT_EQ(f.message.find("arc0"), std::string::npos) << f.message;
      if (f.code == "edge_not_on_curve") ++not_on_curve;
    }
    EXPECT_EQ(not_on_curve, straight_failures);
  };
  // (a) The plain elevation (weights 1, 1, 4/3, 2): the Möbius path.
  Mesh<Rational> m = q.b.mesh();
  const RationalPoly<Rational> plain = euclidean(elevate_to(c, 3));
  ASSERT_EQ(plain.w, (std::vector<Rational>{Rational(1), Rational(1), Rational(4, 3), Rational(2)}));
  set_edge(m, 0, 0, plain.p, plain.w);
  only_straight_edges_fail(m, 1);  // w_0 = 1: only edge 1 (from corner b, w = 2)
  // (b) Its Möbius image w_i * 3 * 2^i.
  std::vector<Rational> mob = plain.w;
  for (int i = 0; i <= 3; ++i) mob[i] *= Rational(3 * (1 << i));
  set_edge(m, 0, 0, plain.p, mob);
  only_straight_edges_fail(m, 2);
  // (c) The arc times the positive factor g(t) = 3 (1 - t) + t (not the
  // unit-end-weight factor, not a Möbius image): g_k = (k/3) h_{k-1} + (3-k) h_k.
  HomogeneousCurve g;
  for (int k = 0; k <= 3; ++k) {
    Vec2<Rational> xy(Rational(0), Rational(0));
    Rational w;
    if (k >= 1) xy += Rational(k) / 3 * c.xy[k - 1], w += Rational(k) / 3 * c.w[k - 1];
    if (k <= 2) xy += Rational(3 - k) * c.xy[k], w += Rational(3 - k) * c.w[k];
    g.xy.push_back(xy);
    g.w.push_back(w);
  }
  const RationalPoly<Rational> ge = euclidean(g);
  ASSERT_EQ(ge.w, (std::vector<Rational>{Rational(3), Rational(7, 3), Rational(8, 3), Rational(2)}));
  set_edge(m, 0, 0, ge.p, ge.w);
  only_straight_edges_fail(m, 2);
  // (d) A wrong factor on the points only: rejected on the arc edge, naming the coefficient.
  Mesh<Rational> bad = m;
  bad.weights[slots(bad, 0, 0)[1]] += 1;
  const CheckResult cr = check_conformance(bad, q.b.curves);
  EXPECT_EQ(cr.finding_count, 6u);  // the arc edge, both straight edges, three coverages
  bool named = false;
  for (const Finding& f : cr.findings)
    if (f.message.rfind("curve_edges[0]", 0) == 0) {
      named = true;
      EXPECT_EQ(f.code, "edge_not_on_curve");
      EXPECT_NE(f.message.find("has Bernstein coefficient 1 (degree 5)"), std::string::npos) << f.message;
    }
  EXPECT_TRUE(named);
}

TEST(RationalConformance, WeightsWithoutTheFactorAreNotTheSameCurve) {
  const QuarterDisk q;
  const RationalPoly<Rational> u = arc_piece(0, Rational(0), Rational(1));
  const std::vector<Rational> unnormalised = {Rational(1), Rational(1), Rational(4, 3), Rational(2)};  // elevate_to(w, 3)
  // The unit-end-weight form's points with the elevated, unnormalised weights.
  Mesh<Rational> m = q.b.mesh();
  set_edge(m, 0, 0, u.p, unnormalised);
  VerifyReport r = verify_mesh(m, q.b.curves);
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("conformance", "edge_not_on_curve")) << r.summary();
  // The arc edge, and the straight edge 1 whose start weight (corner b) is now 2, and their coverages.
  EXPECT_EQ(r.check("conformance")->finding_count, 4u);
  const std::string msg = conformance_message(r);
  EXPECT_EQ(msg.rfind("curve_edges[0] (triangle 0, edge 0) on curve 0 [0, 1]: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("control point 1 is (1, 4/5), the curve's is (1, 2/3)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Bernstein coefficient 1 (degree 5)"), std::string::npos) << msg;
  // The elevated points with the form's weights: rejected as well.
  m = q.b.mesh();
  set_edge(m, 0, 0, euclidean(elevate_to(homogeneous(arc(0)), 3)).p, u.w);
  r = verify_mesh(m, q.b.curves);
  EXPECT_TRUE(r.has("conformance", "edge_not_on_curve")) << r.summary();
  // A non-positive weight is named.
  m = q.b.mesh();
  std::vector<Rational> neg = u.w;
  neg[2] = -1;
  set_edge(m, 0, 0, u.p, neg);
  const CheckResult cr = check_conformance(m, q.b.curves);
  ASSERT_TRUE(cr.has("edge_not_on_curve"));
  EXPECT_NE(cr.findings[0].message.find("weight 2 is not positive"), std::string::npos) << cr.findings[0].message;
}

TEST(RationalConformance, RoundedModeAcceptsTheNearestDoublesOfTheUnitEndWeightFormOnly) {
  const QuarterDisk q;
  const Mesh<Rational> exact = q.b.mesh();
  const Mesh<Rational> m = rounded(exact);
  const auto sl = slots(m, 0, 0);
  ASSERT_NE(m.weights[sl[1]], Rational(5, 6));                 // 5/6 is not a double
  ASSERT_EQ(m.weights[sl[1]], rational_from_double(5.0 / 6.0));  // IEEE division rounds to nearest

  const VerifyReport ok = verify_mesh(m, q.b.curves, rounded_mode());
  EXPECT_TRUE(ok.certified()) << ok.summary();
  EXPECT_FALSE(ok.conforms_exactly);
  const VerifyReport strict = verify_mesh(m, q.b.curves);
  EXPECT_FALSE(strict.certified());
  EXPECT_TRUE(strict.has("conformance", "edge_not_on_curve")) << strict.summary();

  // The exact form itself is exactly on the curve: rounded mode accepts it too.
  const VerifyReport unrounded = verify_mesh(exact, q.b.curves, rounded_mode());
  EXPECT_TRUE(unrounded.certified()) << unrounded.summary();
  EXPECT_TRUE(unrounded.conforms_exactly);

  // One ulp off the nearest double of weight 1 (points untouched).
  Mesh<Rational> off = m;
  off.weights[sl[1]] = rational_from_double(std::nextafter(5.0 / 6.0, 1.0));
  const VerifyReport r = verify_mesh(off, q.b.curves, rounded_mode());
  EXPECT_FALSE(r.certified());
  EXPECT_TRUE(r.has("conformance", "edge_not_on_curve")) << r.summary();
  EXPECT_NE(conformance_message(r).find("weight 1 is "), std::string::npos) << conformance_message(r);
  EXPECT_TRUE(r.check("regularity")->passed());

  // One ulp off in a control point.
  off = m;
  off.control_points[sl[1]].y = rational_from_double(std::nextafter(0.8, 1.0));
  EXPECT_TRUE(verify_mesh(off, q.b.curves, rounded_mode()).has("conformance", "edge_not_on_curve"));

  // The nearest doubles of a non-canonical representation (the plain
  // elevation, exact in exact mode) are not what rounded mode accepts.
  Mesh<Rational> plain = q.b.mesh();
  const RationalPoly<Rational> e = euclidean(elevate_to(homogeneous(arc(0)), 3));
  set_edge(plain, 0, 0, e.p, e.w);
  EXPECT_FALSE(has_edge_finding(check_conformance(plain, q.b.curves), 0));
  const CheckResult pr = check_conformance(rounded(plain), q.b.curves, ConformanceMode::rounded);
  EXPECT_TRUE(has_edge_finding(pr, 0));
  EXPECT_NE(pr.findings[0].message.find("the nearest doubles of the unit-end-weight form's are"), std::string::npos)
      << pr.findings[0].message;
}

TEST(RationalPartition, NestedRationalLoopsAreDecidedValid) {
  const Builder b = annulus();
  const Mesh<Rational> m = b.mesh();
  ASSERT_EQ(m.triangles.size(), 12u);
  const VerifyReport r = verify_mesh(m, b.curves);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_EQ(r.check("partition")->status, CheckStatus::passed);
  EXPECT_EQ(r.partition.boundary_loops, 2u);
  EXPECT_FALSE(r.partition.area_available);

  // Rounded mode: the loops are the mesh's own (rounded) rational edges.
  const VerifyReport rr = verify_mesh(rounded(m), b.curves, rounded_mode());
  EXPECT_TRUE(rr.certified()) << rr.summary();
  EXPECT_EQ(rr.partition.boundary_loops, 2u);
  EXPECT_FALSE(rr.conforms_exactly);
}

TEST(RationalPartition, WronglyOrientedRationalHoleLoopIsDecidedInvalid) {
  const Builder b = square_over_disk();
  const Mesh<Rational> m = b.mesh();
  for (const VerifyReport& r : {verify_mesh(m, b.curves), verify_mesh(rounded(m), b.curves, rounded_mode())}) {
    EXPECT_FALSE(r.certified());
    EXPECT_TRUE(r.check("regularity")->passed()) << r.summary();
    EXPECT_TRUE(r.check("conformance")->passed()) << r.summary();
    EXPECT_TRUE(r.check("continuity")->passed()) << r.summary();
    const CheckResult* p = r.check("partition");
    EXPECT_EQ(p->status, CheckStatus::failed) << r.summary();  // decided, not undecided
    EXPECT_EQ(p->finding_count, 1u) << r.summary();
    ASSERT_TRUE(r.has("partition", "loop_orientation")) << r.summary();
    EXPECT_NE(p->findings[0].message.find("(nesting depth 1) is oriented counter-clockwise"), std::string::npos)
        << p->findings[0].message;
    EXPECT_EQ(r.partition.boundary_loops, 2u);
  }
  // The disk alone (one loop) is a valid domain.
  Builder disk = square_over_disk();
  CurveSet c;
  c.domain = DomainMode::closed;
  for (int k = 0; k < 4; ++k) c.curves.push_back(arc(k));
  Mesh<Rational> dm = disk.mesh();
  dm.triangles.erase(dm.triangles.begin(), dm.triangles.begin() + 2);
  dm.control_points.erase(dm.control_points.begin(), dm.control_points.begin() + 2 * std::ptrdiff_t(dm.points_per_triangle()));
  dm.weights.erase(dm.weights.begin(), dm.weights.begin() + 2 * std::ptrdiff_t(dm.points_per_triangle()));
  dm.curved.erase(dm.curved.begin(), dm.curved.begin() + 2);
  dm.curve_edges.clear();
  for (CurveEdge ce : disk.tags)
    if (ce.curve < 4) ce.triangle -= 2, dm.curve_edges.push_back(ce);
  const VerifyReport r = verify_mesh(dm, c);
  EXPECT_TRUE(r.certified()) << r.summary();
  EXPECT_EQ(r.partition.boundary_loops, 1u);
}
