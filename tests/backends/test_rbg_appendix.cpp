// RBG App. A placements (backends/rbg_appendix_placement.hpp): exact values
// on a hand-computed arch, the visibility cones against a brute-force
// visibility test, the Sec. 3.3 case, and termination at sharp corners.
#include <gtest/gtest.h>

#include "backends/construction_rbg.hpp"
#include "tests/backends/piece_fixtures.hpp"
#include "backends/curve_axis.hpp"
#include "backends/pipeline.hpp"
#include "core/rational_bezier.hpp"
#include "datasets_gen/datasets.hpp"
#include "datasets_gen/named.hpp"
#include "verify/verify_mesh.hpp"


namespace bguard::test {
namespace {

using B = ExactBackend;
using Q = ExactBackend::FT;
using Conepair = RbgConstruction<B, ConstructionId::rbg_conepair>;
using Visibility = RbgConstruction<B, ConstructionId::rbg_visibility>;


/// "(x, y)" exactly, for readable comparisons.
std::string str(const Vec2<Q>& v) { return "(" + rational_to_string(v.x) + ", " + rational_to_string(v.y) + ")"; }

ConstructionContext<B> context() {
  ConstructionContext<B> ctx;
  ctx.mu = Q(1, 100);
  return ctx;
}

// The arch p = (0,0), (1,1), (2,1), (3,0) guarded above, by hand: d = (1, 0)
// (the chord, 1-norm unit), n = (0, 1); v+ = (1,1), v- = (1,-1), unit weights
// (red cones = blue cones). k_0(t) = [-t, t], k_1(t) = [2-t, t], k_2(t) =
// [3-t, t+1]; t_min = 1 (m_1 = p_1, m_2 = p_2); delta = mu w^2/w_hat = 3/100;
// r_0 = t meets l_2 = 3-t at t = 3/2. Candidates: b = 1 (L at 1.03, q_0 =
// (1, 1.03), q_2 = (2, 1.03), tip level 1.545) and b = 3/2 - delta (L at 3/2,
// q_0 = (1.47, 1.5), q_2 = (1.53, 1.5), tip level 1.5 * 1.5/1.47 = 75/49);
// q_1 = 1/2 (max(1.47, l_1 = 0.5) + min(1.53, r_1 = 1.5)) = 1.485. Sec. 3.3's
// tip, the common region's lowest point (3/2, 3/2) raised by delta, is at
// 153/100 < 75/49: on this arch App. A's candidates cannot beat it.
const Poly<Q> kArch{{0, 0}, {1, 1}, {2, 1}, {3, 0}};

TEST(RbgAppendix, ConePairCandidatesOfTheArchAreTheHandComputedOnes) {
  const auto ctx = context();
  const Piece<B> p = left_piece(kArch);
  const auto f = Conepair::frame(p, 0, ctx);
  ASSERT_TRUE(f);
  const auto row = rbg::place_appendix<B>(*f, Q(3, 100), false);
  ASSERT_TRUE(row);
  EXPECT_EQ(str(row->d), "(1, 0)");
  EXPECT_EQ(str(row->tip), "(3/2, 75/49)");
  ASSERT_EQ(row->q.size(), 3u);
  EXPECT_EQ(str(row->q[0]), "(147/100, 3/2)");
  EXPECT_EQ(str(row->q[1]), "(297/200, 3/2)");
  EXPECT_EQ(str(row->q[2]), "(153/100, 3/2)");
  // Visibility: for this convex arch every visibility cone is a half-plane
  // bounded by its control segment, and the red cones bind: the same element.
  const auto vis = rbg::place_appendix<B>(*f, Q(3, 100), true);
  ASSERT_TRUE(vis);
  EXPECT_EQ(str(vis->tip), str(row->tip));
  EXPECT_EQ(vis->q, row->q);
  // The construction takes the lower tip, Sec. 3.3's, and counts it.
  std::size_t counted = 0;
  auto counting = ctx;
  counting.sec33_placements = &counted;
  const auto pl = Conepair::place(*f, p, counting);
  ASSERT_TRUE(pl);
  EXPECT_EQ(str(pl->tip), "(3/2, 153/100)");
  EXPECT_EQ(counted, 1u);
}

TEST(RbgAppendix, ChordFrameGivesTheSamePlacementAsTheUnitFrame) {
  // line_frame() without `unit_d` (the exact backend's frame): with delta / w
  // for delta the same tip and q, rationals equal, and d the chord itself;
  // the same through filtered numbers (place_appendix_filtered()).
  const auto ctx = context();
  auto check = [&](const Piece<B>& p, int side) {
    const auto f = Conepair::frame(p, side, ctx);
    if (!f) return 0;
    const Vec2<Q> chord = f->p.back() - f->p.front();
    const Q w = B::norm(chord);
    const Q delta = ctx.mu * (w * w / p.w_hat), delta_w = ctx.mu * (w / p.w_hat);
    int placed = 0;
    for (bool vis : {false, true}) {
      const auto unit = rbg::place_appendix<B>(*f, delta, vis);
      const auto raw = rbg::place_appendix<B>(*f, delta_w, vis, false);
      const auto lazy = rbg::place_appendix_filtered<B>(*f, delta, vis, &delta_w);
      EXPECT_EQ(bool(unit), bool(raw));
      EXPECT_EQ(bool(unit), bool(lazy));
      if (!unit || !raw || !lazy) continue;
      ++placed;
      EXPECT_EQ(str(raw->tip), str(unit->tip));
      EXPECT_EQ(raw->q, unit->q);
      EXPECT_EQ(str(raw->d), str(chord));
      EXPECT_EQ(str(lazy->tip), str(unit->tip));
      EXPECT_EQ(lazy->q, unit->q);
      EXPECT_EQ(str(lazy->d), str(chord));
      // The closed-form net of an App. A placement is complete_curved_net()'s.
      const int n = int(f->p.size()) - 1;
      std::vector<Vec2<Q>> a(triangle_point_count(n)), b(a.size());
      const bool built_a = complete_curved_net<B>(f->p, unit->tip, unit->d, unit->q, a.data());
      const bool built_b = rbg::appendix_net_exact(f->p, unit->tip, unit->q, b.data());
      EXPECT_TRUE(built_a);
      EXPECT_TRUE(built_b);
      if (built_a && built_b) EXPECT_EQ(a, b);
    }
    return placed;
  };
  int placed = check(left_piece(kArch), 0);
  for (const auto& inst : gen::named_instances("rbg-fig7")) {
    SCOPED_TRACE(inst.name);
    const auto& c = inst.set.curves.front();
    Piece<B> p;
    p.c = convert_poly<Q>(c.poles);
    if (!c.is_polynomial()) {
      const auto form = unit_end_weight_form(homogeneous(c));
      p.c = convert_poly<Q>(form.p);
      p.w.assign(form.w.begin(), form.w.end());
    }
    p.w_hat = B::norm(p.c.front() - p.c.back());
    for (int side = 0; side < 2; ++side) placed += check(p, side);
  }
  EXPECT_GT(placed, 4);
}

TEST(RbgAppendix, Fig7ElementsAreNeverTallerThanSec33AndSometimesLess) {
  // RBG App. A: "less tall (and less distorted)" elements. Every side of
  // every Fig. 7 curve, every o: App. A's element is at most as tall as
  // Sec. 3.3's and strictly less tall on some; each passes its self-check.
  const auto ctx0 = context();
  int lower[2] = {0, 0}, sides = 0;
  for (const auto& inst : gen::named_instances("rbg-fig7"))
    for (OPoint o : {OPoint::midpoint, OPoint::p0, OPoint::below_w, OPoint::below_half_w}) {
      SCOPED_TRACE(inst.name + " o=" + to_string(o));
      auto ctx = ctx0;
      ctx.o_point = o;
      const auto& c = inst.set.curves.front();
      Piece<B> base;
      base.c = convert_poly<Q>(c.poles);
      if (!c.is_polynomial()) {  // the pipeline's form of a rational curve
        const auto form = unit_end_weight_form(homogeneous(c));
        base.c = convert_poly<Q>(form.p);
        base.w.assign(form.w.begin(), form.w.end());
      }
      base.w_hat = B::norm(base.c.front() - base.c.back());
      if (!RbgConstruction<B>::guardable(base, ctx)) continue;  // bisected first: not this comparison
      for (int k = 0; k < 2; ++k) {
        Piece<B> a = base, x = base;
        ASSERT_TRUE(RbgConstruction<B>::make_guarded(a, ctx));
        const bool ok = k == 0 ? Conepair::make_guarded(x, ctx) : Visibility::make_guarded(x, ctx);
        ASSERT_TRUE(ok);
        // Tip levels along each side's axis normal (what place() compares).
        for (int side = 0; side < 2; ++side) {
          const auto f = RbgConstruction<B>::frame(base, side, ctx);
          ASSERT_TRUE(f);
          const Q level_a = dot(f->axis.n, a.tip[std::size_t(side)]);
          const Q level_x = dot(f->axis.n, x.tip[std::size_t(side)]);
          EXPECT_LE(level_x, level_a);
          if (level_x < level_a) ++lower[k];
        }
        const int n = int(base.c.size()) - 1;
        std::vector<Vec2<Q>> net(triangle_point_count(n));
        std::vector<Q> w(net.size());
        for (int side = 0; side < 2; ++side)
          EXPECT_EQ(k == 0 ? Conepair::element(x, side, ctx, net.data(), w.data(), true)
                           : Visibility::element(x, side, ctx, net.data(), w.data(), true),
                    "");
      }
      ++sides;
    }
  EXPECT_GT(sides, 10);
  EXPECT_GT(lower[0], 0);
  EXPECT_GT(lower[1], 0);
}

/// Brute force: is some control-polygon point strictly inside the open
/// triangle (a, b, r)? Vertices and 16 points per edge (exact rationals).
bool polygon_enters(const Poly<Q>& p, const Vec2<Q>& a, const Vec2<Q>& b, const Vec2<Q>& r) {
  auto inside = [&](const Vec2<Q>& x) {
    return B::orientation(a, b, x) > 0 && B::orientation(b, r, x) > 0 && B::orientation(r, a, x) > 0;
  };
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
    for (int s = 0; s <= 16; ++s)
      if (inside(p[k] + Q(s, 16) * (p[k + 1] - p[k]))) return true;
  return false;
}

TEST(RbgAppendix, VisibilityConesSeeTheirSegmentAndContainTheBlueCones) {
  // A d-monotone polygon with a turn back up: p_3 and p_4 lie left of the
  // line p_0 p_1 and hide parts of it (App. A: the triangle (p_i, p_{i+1}, r)
  // positively oriented with its interior free of the polygon).
  const Poly<Q> p{{0, 0}, {2, 0}, {3, Q(-1, 2)}, {4, 1}, {5, 3}};
  const Poly<Q> v = control_vectors(p);
  const auto cone = vector_cone<B>(v.begin(), v.end());
  ASSERT_TRUE(cone);
  const auto [vm, vp] = *cone;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    SCOPED_TRACE(i);
    const auto hs = rbg::visibility_halfplanes<B>(p, i);
    int seen = 0, blue = 0, hidden = 0;
    for (int x = -8; x <= 16; ++x)
      for (int y = -4; y <= 12; ++y) {
        const Vec2<Q> r{Q(x, 2), Q(y, 2)};
        if (B::orientation(p[i], p[i + 1], r) <= 0) continue;  // not a proper triangle
        bool member = true;
        for (const auto& h : hs) member = member && sgn(cross(h.first, r - h.second)) >= 0;
        const bool enters = polygon_enters(p, p[i], p[i + 1], r);
        // Sound: a point of the cone sees the whole segment.
        if (member) EXPECT_FALSE(enters) << "r = (" << x << "/2, " << y << "/2)";
        // Larger than the blue cone V1_i (apex p_i, from v+ ccw to -v-).
        if (sgn(cross(vp, r - p[i])) >= 0 && sgn(cross(vm, r - p[i])) >= 0) {
          EXPECT_TRUE(member) << "r = (" << x << "/2, " << y << "/2)";
          ++blue;
        }
        seen += member;
        hidden += enters;
      }
    EXPECT_GT(seen, blue);  // strictly larger than V1_i on this polygon
    if (i == 0) EXPECT_GT(hidden, 0);  // p_3, p_4 hide part of the plane from p_0 p_1
  }
}

/// Instance `index` of `bguard gen DATASET --rational --seed 1 --count count`.
gen::Instance rational_instance(const char* dataset, std::size_t count, std::size_t index) {
  gen::GenParams gp;
  gp.dataset = dataset;
  gp.count = count;
  gp.rational = true;
  EXPECT_EQ(gen::validate(gp), "");
  return gen::generate_instance(gp, index);
}

/// The verifier's verdict: exact conformance for exact meshes, rounded for doubles.
template <class FT>
bool certified(const PipelineResult<FT>& r, const CurveSet& set) {
  verify::VerifyOptions vo;
  vo.quality = false;
  if (!std::is_same_v<FT, Rational>) vo.conformance = verify::ConformanceMode::rounded;
  const auto rep = verify::verify_mesh(exact_copy(r.mesh), set, vo);
  EXPECT_TRUE(rep.certified()) << rep.summary();
  return rep.certified();
}

template <class Backend>
PipelineResult<typename Backend::MeshFT> mesh(const CurveSet& set, ConstructionId c) {
  PipelineOptions opt;
  opt.construction = c;
  return run_pipeline<Backend>(set, opt);
}

TEST(RbgAppendix, SharpCornersOfTheGearNeedNoMoreBisectionsThanRbg) {
  // The gear's sharp corners: with q_0 straight above p_0 (the paper's shift
  // taken literally when t_min = 0) step (2) needed 1870 bisections, rbg 14.
  const auto inst = gen::named_instances("rbg-fig9-gear").front();
  const auto base = mesh<FloatBackend>(inst.set, ConstructionId::rbg);
  ASSERT_TRUE(base.ok) << base.reason;
  for (ConstructionId c : {ConstructionId::rbg_conepair, ConstructionId::rbg_visibility}) {
    SCOPED_TRACE(to_string(c));
    const auto r = mesh<FloatBackend>(inst.set, c);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_LE(r.stats.count("step2", "bisections"), base.stats.count("step2", "bisections"));
    EXPECT_TRUE(certified(r, inst.set));
  }
}

TEST(RbgAppendix, RationalAInstancesWithAxisFramedSidesAreCertified) {
  // gen A --rational --seed 1, instances 2, 51, 53: with L along the side
  // frame's axis (not the chord) each got one element the verifier certified
  // irregular (rbg_appendix_placement.hpp, line_frame()); App. A now keeps to
  // the chord frame and these are certified on both backends.
  for (std::size_t index : {2u, 51u, 53u}) {
    const auto inst = rational_instance("A", 54, index);
    SCOPED_TRACE(inst.name);
    const auto r = mesh<B>(inst.set, ConstructionId::rbg_conepair);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_TRUE(certified(r, inst.set));
  }
}

TEST(RbgAppendix, HeightsAreChordDistancesSoTheTallerPieceIsBisected) {
  // gen D --rational --seed 1, instance 69: with the tip's level along the
  // side axis as its height, an App. A tip below p_0 in that direction gave a
  // piece of curve 53 a negative height; step (2) bisected its neighbour on
  // curve 38 instead, 29853 times, until the float backend's resolution
  // (rbg needs 49; the exact run timed out after 600 s).
  const auto inst = rational_instance("D", 70, 69);
  const auto r = mesh<FloatBackend>(inst.set, ConstructionId::rbg_visibility);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(r.stats.count("step2", "bisections"), 100u);
  EXPECT_TRUE(certified(r, inst.set));
}

/// Instance `index` of `bguard gen DATASET --seed 1 --count count` (polynomial).
gen::Instance polynomial_instance(const char* dataset, std::size_t count, std::size_t index) {
  gen::GenParams gp;
  gp.dataset = dataset;
  gp.count = count;
  EXPECT_EQ(gen::validate(gp), "");
  return gen::generate_instance(gp, index);
}

template <class Backend>
void expect_visibility_is_conepair_on_polynomial_input() {
  // With unit weights the auxiliary points are the control points (RBG
  // Sec. 3.3: p'_i = (1 - w_i) o + w_i p_i), so the red cones are the blue
  // ones and s2_i = s1_i. The visibility cone contains the blue cone (App. A),
  // so visibility segment cap s2_i = s1_i cap s2_i = k_i, which is already
  // well-ordered (App. A Prop. 1): trimming leaves it, and both constructions
  // place the same second row. Their meshes must be equal point for point.
  for (const char* ds : {"A", "B", "C", "D"})
    for (std::size_t index : {0u, 1u}) {
      const auto inst = polynomial_instance(ds, 2, index);
      SCOPED_TRACE(inst.name);
      const auto cp = mesh<Backend>(inst.set, ConstructionId::rbg_conepair);
      const auto vis = mesh<Backend>(inst.set, ConstructionId::rbg_visibility);
      ASSERT_TRUE(cp.ok) << cp.reason;
      ASSERT_TRUE(vis.ok) << vis.reason;
      EXPECT_GT(cp.stats.count("step1", "pieces"), 0u);
      EXPECT_EQ(cp.mesh.triangles, vis.mesh.triangles);
      EXPECT_EQ(cp.mesh.curved, vis.mesh.curved);
      for (const char* st : {"step1", "step2"})
        EXPECT_EQ(cp.stats.count(st, "bisections"), vis.stats.count(st, "bisections")) << st;
      if constexpr (std::is_same_v<Backend, ExactBackend>) {
        EXPECT_TRUE(cp.mesh.control_points == vis.mesh.control_points);
        EXPECT_TRUE(cp.mesh.vertices == vis.mesh.vertices);
      } else {
        // The same exact placement reached through different expressions
        // (trimmed bounds) has different enclosures, whose midpoints are the
        // doubles read (LazyNumbers::approx): equal up to rounding, so only
        // the combinatorics are compared; both meshes are certified.
        EXPECT_TRUE(certified(cp, inst.set));
        EXPECT_TRUE(certified(vis, inst.set));
      }
    }
}

TEST(RbgAppendix, OnPolynomialInputVisibilityConesPlaceAsConePairsExact) {
  expect_visibility_is_conepair_on_polynomial_input<ExactBackend>();
}

TEST(RbgAppendix, OnPolynomialInputVisibilityConesPlaceAsConePairsFloat) {
  expect_visibility_is_conepair_on_polynomial_input<FloatBackend>();
}

TEST(RbgPremise, PositivelyOrientedNetThatWindsOverItselfIsRefused) {
  // A degree-2 net whose four triangles are all positively oriented but
  // whose boundary polygon crosses itself (the triangles fan around p_{1,1,0}
  // by more than a full turn): orientation alone would pass it; Lemma 5
  // needs a simple triangulation, so the boundary must be simple too.
  using B = ExactBackend;
  using V = Vec2<Q>;
  const int n = 2;
  const std::vector<V> net{{1, 1}, {0, -1}, {-1, -4}, {4, 2}, {0, 0}, {-3, -1}};  // bernstein_index layout
  for (int i = 1; i <= n; ++i)
    for (int j = 0; j <= n - i; ++j) {
      const V& a = net[bernstein_index(n, i, j)];
      const V& b = net[bernstein_index(n, i - 1, j + 1)];
      const V& c = net[bernstein_index(n, i - 1, j)];
      ASSERT_GT(B::orientation(a, b, c), 0);
      if (i >= 2) {
        ASSERT_GT(B::orientation(b, net[bernstein_index(n, i - 2, j + 1)], c), 0);
      }
    }
  EXPECT_FALSE(rbg::net_boundary_is_simple<B>(net.data(), n));
  // The lattice net (a convex triangle) of the same degree is simple.
  std::vector<V> ordered(6);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) ordered[bernstein_index(n, i, j)] = V{Q(j), Q(n - i - j)};
  EXPECT_TRUE(rbg::net_boundary_is_simple<B>(ordered.data(), n));
}

}  // namespace
}  // namespace bguard::test

namespace bguard::test {
namespace {

// rbg_interval_numbers.hpp: the rounding backends' placements first in
// plain intervals. Where the intervals decide, the result must be
// LazyNumbers' (same decisions, same approximations: the meshes are
// unchanged); where they do not, IntervalNumbers must say so (Undecided)
// rather than decide.
TEST(RbgIntervalNumbers, DecidedPlacementsAreTheLazyOnesAndUndecidedOnesThrow) {
  using F = FloatBackend;
  using I = IntervalNumbers;
  using L = LazyNumbers;
  using FConepair = RbgConstruction<F, ConstructionId::rbg_conepair>;
  ConstructionContext<F> ctx;
  ctx.mu = 0.01;
  std::vector<Piece<F>> pieces;
  auto add = [&](const Poly<Rational>& c, const std::vector<Rational>& w) {
    Piece<F> p;
    for (const auto& v : c) p.c.push_back({nearest_double(v.x), nearest_double(v.y)});
    for (const auto& x : w) p.w.push_back(nearest_double(x));
    p.w_hat = F::norm(p.c.front() - p.c.back());
    pieces.push_back(std::move(p));
  };
  add({{0, 0}, {1, 1}, {2, 1}, {3, 0}}, {});
  auto add_curve = [&](const InputCurve& c) {
    if (c.is_polynomial()) return add(c.poles, {});
    const auto form = unit_end_weight_form(homogeneous(c));
    add(form.p, std::vector<Rational>(form.w.begin(), form.w.end()));
  };
  for (const auto& inst : gen::named_instances("rbg-fig7")) add_curve(inst.set.curves.front());
  const auto d = rational_instance("D", 6, 0);
  for (std::size_t k = 0; k < 30 && k < d.set.curves.size(); ++k) add_curve(d.set.curves[k]);
  int decided = 0, undecided = 0, none = 0, frames = 0;
  for (const auto& p : pieces)
    for (int side = 0; side < 2; ++side) {
      const auto f = FConepair::frame(p, side, ctx);
      if (!f) continue;
      ++frames;
      const double w = F::norm(f->p.back() - f->p.front()), delta = ctx.mu * (w * w / p.w_hat);
      for (bool vis : {false, true}) {
        const auto lazy = rbg::place_appendix<L>(rbg::copy_frame<L::FT>(*f, [](const Vec2<double>& v) { return L::of(v); }),
                                                 L::of(delta), vis, true);
        try {
          const auto iv = rbg::place_appendix<I>(rbg::copy_frame<I::FT>(*f, [](const Vec2<double>& v) { return I::of(v); }),
                                                 I::of(delta), vis, true);
          ASSERT_EQ(bool(iv), bool(lazy));
          if (!iv) {
            ++none;
            continue;
          }
          ASSERT_EQ(iv->q.size(), lazy->q.size());
          EXPECT_EQ(I::approx(iv->tip.x), L::approx(lazy->tip.x));
          EXPECT_EQ(I::approx(iv->tip.y), L::approx(lazy->tip.y));
          for (std::size_t i = 0; i < iv->q.size(); ++i) {
            EXPECT_EQ(I::approx(iv->q[i].x), L::approx(lazy->q[i].x));
            EXPECT_EQ(I::approx(iv->q[i].y), L::approx(lazy->q[i].y));
          }
          ++decided;
        } catch (const I::Undecided&) {
          ++undecided;
        } catch (const CGAL::Uncertain_conversion_exception&) {
          ++undecided;
        }
      }
      // Sec. 3.3's tip base: tip_base_of() (intervals first) against the lazy path alone.
      const auto hs = rbg::common_region<F>(*f);
      std::vector<rbg::HalfPlane<L::FT>> e;
      for (const auto& h : hs) e.push_back({L::of(h.u), L::of(h.a)});
      Poly<L::FT> ce;
      for (const auto& v : f->p) ce.push_back(L::of(v));
      const auto lazy_base = rbg::tip_base<L>(e, ce, L::of(f->axis.d), L::of(f->axis.n));
      const auto base = rbg::tip_base_of<F>(hs, f->p, f->axis.d, f->axis.n);
      ASSERT_EQ(bool(base), bool(lazy_base));
      if (base) {
        EXPECT_EQ(base->x, L::approx(lazy_base->x));
        EXPECT_EQ(base->y, L::approx(lazy_base->y));
      }
    }
  // Both paths are taken here: whole curves (not the pipeline's pieces,
  // where the intervals decided every App. A placement of rational D_0000)
  // tie often; every decided placement is the lazy one.
  EXPECT_GT(decided, 0);
  EXPECT_GT(undecided, 0);
  EXPECT_EQ(decided + undecided + none, 2 * frames);
  // Undecided comparisons and reads throw instead of deciding.
  EXPECT_THROW(I::compare(I::FT(0, 1), I::FT(0.5)), I::Undecided);
  EXPECT_THROW(I::sign(I::FT(-1, 1)), I::Undecided);
  EXPECT_THROW(I::approx(I::FT(1, 2)), I::Undecided);
  EXPECT_EQ(I::compare(I::FT(0.5), I::FT(0.5)), 0);
  EXPECT_EQ(I::approx(I::FT(0.25)), 0.25);
}

}  // namespace
}  // namespace bguard::test
