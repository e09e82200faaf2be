// The exact backend's fast paths compute the same numbers as the reference
// formulas they replace (docs/design.md, "Exact speed"): small-integer
// combinations with shared gcds, the filtered lowest point and tip base of
// the common region, Sec. 3.3's placement, the closed-form net, and the
// straight elements' points, and the filtered (lazy) numbers of the tip
// base and of App. A's placements. Random and degenerate inputs (ties, parallel
// and concurrent lines, shared denominators) against plain rational
// arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "backends/construction_rbg.hpp"
#include "backends/exact_combination.hpp"
#include "backends/float_backend.hpp"
#include "backends/rbg_appendix_placement.hpp"
#include "backends/straight_element.hpp"

namespace bguard::test {
namespace {

using Q = Rational;
using V = Vec2<Q>;
using B = ExactBackend;

Q random_rational(std::mt19937_64& rng, int bits) {
  std::uniform_int_distribution<int> b(1, bits);
  mpz_class num = 0, den = 0;
  const int nb = b(rng), db = b(rng);
  for (int i = 0; i < nb; ++i) num = 2 * num + int(rng() & 1);
  for (int i = 0; i < db; ++i) den = 2 * den + int(rng() & 1);
  if (den == 0) den = 1;
  if (rng() & 1) num = -num;
  Q q(num, den);
  q.canonicalize();
  return q;
}

TEST(RationalCombination, EqualsPlainArithmetic) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 3000; ++round) {
    // Terms sharing big factors in their denominators (as the net's points do), zeros, negatives.
    const Q shared = random_rational(rng, 200);
    Q x[3];
    for (Q& v : x) {
      switch (rng() % 5) {
        case 0: v = 0; break;
        case 1: v = random_rational(rng, 300); break;
        case 2: v = random_rational(rng, 100) * shared; break;
        case 3: v = random_rational(rng, 100) / (shared == 0 ? Q(3) : shared); break;
        default: v = Q(int(rng() % 17) - 8, 1 + int(rng() % 12)); break;
      }
      v.canonicalize();
    }
    const int terms = 1 + int(rng() % 3);
    const RationalCombination comb(&x[0], terms > 1 ? &x[1] : nullptr, terms > 2 ? &x[2] : nullptr);
    // Batches: the same values as one by one (shared and separate gcds).
    {
      const unsigned long div = 1 + rng() % RationalCombination::kMaxCoefficient;
      std::vector<std::array<unsigned long, 3>> cs(1 + rng() % 20);
      for (auto& c : cs)
        for (int i = 0; i < terms; ++i) c[std::size_t(i)] = rng() % (rng() % 8 == 0 ? 40 : 6);
      std::vector<Q> got(cs.size());
      comb.many(cs.data(), cs.size(), div, got.data());
      for (std::size_t v = 0; v < cs.size(); ++v) {
        Q expect = 0;
        for (int i = 0; i < terms; ++i) expect += Q(mpz_class(cs[v][std::size_t(i)])) * x[i];
        expect /= Q(mpz_class(div));
        ASSERT_EQ(got[v], expect);
        Q canon = got[v];
        canon.canonicalize();
        ASSERT_EQ(got[v].get_num(), canon.get_num());
        ASSERT_EQ(got[v].get_den(), canon.get_den());
      }
    }
    for (int k = 0; k < 8; ++k) {
      std::array<unsigned long, 3> c{0, 0, 0};
      const unsigned long limit = (rng() % 4 == 0) ? 100 : RationalCombination::kMaxCoefficient + 1;
      for (int i = 0; i < terms; ++i) c[std::size_t(i)] = rng() % limit;
      const unsigned long div = 1 + rng() % ((rng() % 4 == 0) ? 60 : RationalCombination::kMaxCoefficient);
      Q expect = 0;
      for (int i = 0; i < terms; ++i) expect += Q(mpz_class(c[std::size_t(i)])) * x[i];
      expect /= Q(mpz_class(div));
      const Q got = comb(c, div);
      ASSERT_EQ(got, expect);
      // Canonical, so that every later operation and the output text are the same.
      Q canon = got;
      canon.canonicalize();
      ASSERT_EQ(got.get_num(), canon.get_num()) << x[0] << " " << x[1] << " " << x[2] << " c " << c[0] << " " << c[1] << " " << c[2] << " k " << div;
      ASSERT_EQ(got.get_den(), canon.get_den());
    }
  }
}

// The exact backend's numbers, for the construction tests below.
using E = ExactBackend::FT;
using EV = Vec2<E>;

std::vector<rbg::HalfPlane<E>> random_halfplanes(std::mt19937_64& rng, bool small) {
  std::vector<rbg::HalfPlane<E>> hs(2 + rng() % 4);
  for (auto& h : hs) {
    if (small) {  // small integers: parallel, concurrent and tied vertices
      h.u = {int(rng() % 5) - 2, int(rng() % 5) - 2};
      h.a = {int(rng() % 5) - 2, int(rng() % 5) - 2};
    } else {
      h.u = {random_rational(rng, 60), random_rational(rng, 60)};
      h.a = {random_rational(rng, 60), random_rational(rng, 60)};
    }
    if (h.u == EV{}) h.u = {1, 0};
  }
  return hs;
}

TEST(RbgFilteredRegion, LowestPointAndTipBaseEqualTheReference) {
  std::mt19937_64 rng(11);
  for (int round = 0; round < 4000; ++round) {
    const bool small = round % 2 == 0;
    const auto hs = random_halfplanes(rng, small);
    const EV up = small ? EV{int(rng() % 3) - 1, 1} : EV{random_rational(rng, 40), random_rational(rng, 40)};
    ASSERT_EQ(rbg::lowest_point_filtered(hs, up), rbg::lowest_point(hs, up));
    Poly<E> c(2 + rng() % 4);
    for (auto& p : c) p = small ? EV{int(rng() % 7) - 3, int(rng() % 7) - 3} : EV{random_rational(rng, 40), random_rational(rng, 40)};
    // d perpendicular to up (as the side frame's axis and normal) or not.
    const EV d = rng() % 3 ? EV{up.y, -up.x} : EV{random_rational(rng, 20), random_rational(rng, 20)};
    ASSERT_EQ(rbg::tip_base_filtered(hs, c, d, up), rbg::tip_base(hs, c, d, up));
    // Filtered numbers (LazyNumbers) decide as the exact ones and evaluate
    // to the same point, ties (small integers: parallel and concurrent
    // lines, vertices on the slab lines) included.
    using L = LazyNumbers;
    std::vector<rbg::HalfPlane<L::FT>> lhs;
    for (const auto& h : hs) lhs.push_back({L::of(h.u), L::of(h.a)});
    Poly<L::FT> lc;
    for (const auto& v : c) lc.push_back(L::of(v));
    const auto lazy = rbg::tip_base<L>(lhs, lc, L::of(d), L::of(up));
    const auto exact = rbg::tip_base(hs, c, d, up);
    ASSERT_EQ(lazy.has_value(), exact.has_value());
    if (exact) {
      ASSERT_EQ((EV{L::exact(lazy->x), L::exact(lazy->y)}), *exact);
    }
  }
}

/// Rational and polynomial pieces as the datasets make them (dyadic points
/// and weights), bisected to random depths.
std::vector<Piece<B>> random_pieces(std::mt19937_64& rng, int count) {
  std::vector<Piece<B>> out;
  std::uniform_real_distribution<double> unit(0, 1), weight(0.1, 10);
  for (int k = 0; k < count; ++k) {
    const int degree = 1 + int(rng() % 4);
    const bool rational = rng() % 4 != 0;
    InputCurve curve;
    Vec2<Rational> p = {rational_from_double(float(unit(rng))), rational_from_double(float(unit(rng)))};
    for (int i = 0; i <= degree; ++i) {
      curve.poles.push_back(p);
      p = p + Vec2<Rational>{rational_from_double(float(unit(rng) * 0.1)), rational_from_double(float((unit(rng) - 0.5) * 0.1))};
      if (rng() % 8 == 0 && i + 1 <= degree) p = curve.poles.back() + curve.poles.back() - curve.poles[i == 0 ? 0 : i - 1];
    }
    if (rational) {
      for (int i = 0; i <= degree; ++i)
        curve.weights.push_back(i == 0 || i == degree ? Rational(1) : rational_from_double(float(weight(rng))));
    }
    Piece<B> piece;
    if (rational) {
      piece.hom = integral(homogeneous(curve));
      set_rational_form(piece);
    } else {
      piece.c = convert_poly<E>(curve.poles);
    }
    const int depth = int(rng() % 5);
    for (int i = 0; i < depth; ++i) piece = (rng() & 1) ? bisect_piece(piece).first : bisect_piece(piece).second;
    piece.w_hat = B::norm(piece.c.front() - piece.c.back()) * (1 + int(rng() % 4));
    if (piece.w_hat == 0) continue;
    out.push_back(std::move(piece));
  }
  return out;
}

TEST(RbgExactPlacement, EqualsTheReferenceFormulasAndNets) {
  std::mt19937_64 rng(5);
  int placed = 0, unguardable = 0;
  for (OPoint o : {OPoint::midpoint, OPoint::p0, OPoint::below_w}) {
    ConstructionContext<B> ctx;
    ctx.mu = E(1, 100);
    ctx.o_point = o;
    ctx.short_choices = false;  // the formulas (short tips: RbgShortTip below)
    for (const Piece<B>& p : random_pieces(rng, 300)) {
      for (int side = 0; side < 2; ++side) {
        const auto f = RbgConstruction<B>::frame(p, side, ctx);
        ASSERT_EQ(rbg::guardable_side_exact(p.c, p.w, side == 1, o), f.has_value());
        if (!f) {
          ++unguardable;
          continue;
        }
        const auto fast = RbgConstruction<B>::place_sec33_exact(*f, p, ctx);
        const auto ref = RbgConstruction<B>::place_sec33_reference(*f, p, ctx);
        ASSERT_EQ(fast.has_value(), ref.has_value());
        if (!fast) continue;
        ++placed;
        ASSERT_EQ(fast->tip, ref->tip);
        ASSERT_EQ(fast->q, ref->q);
        EXPECT_TRUE(fast->sec33 && ref->sec33);
        if (fast->height) {
          ASSERT_EQ(*fast->height, dot(f->axis.n, fast->tip - f->p.front()));
        }
        const int n = int(f->p.size()) - 1;
        std::vector<EV> a(triangle_point_count(n)), b(a.size());
        const bool ok_ref = complete_curved_net<B>(f->p, ref->tip, f->axis.d, ref->q, a.data());
        const bool ok_fast = n >= 2 ? rbg::sec33_net_exact(f->p, fast->tip, f->axis.d, fast->q, true, b.data())
                                    : complete_curved_net<B>(f->p, fast->tip, f->axis.d, fast->q, b.data());
        ASSERT_EQ(ok_fast, ok_ref);
        if (ok_ref) {
          ASSERT_EQ(a, b);
        }
        // The placement make_guarded() keeps (only q_0, q_{n-1}) gives the same net.
        if (n >= 3) {
          auto lazy = RbgConstruction<B>::place_sec33_exact(*f, p, ctx, false);
          ASSERT_TRUE(lazy && !lazy->q_complete);
          ASSERT_EQ(lazy->q.front(), ref->q.front());
          ASSERT_EQ(lazy->q.back(), ref->q.back());
          std::vector<EV> c2(a.size());
          ASSERT_EQ(rbg::sec33_net_exact(f->p, lazy->tip, f->axis.d, lazy->q, false, c2.data()), ok_ref);
          if (ok_ref) {
            ASSERT_EQ(a, c2);
          }
        }
      }
    }
  }
  EXPECT_GT(placed, 500);
  EXPECT_GT(unguardable, 50);
}

// Issue 10: with short choices the Sec. 3.3 placement takes a short tip
// (rbg::short_tip()) where one is valid. Every such placement exists where
// the formula's does, its net meets Theorem 1's premise (Lemma 4 sectors on
// the auxiliary net, Lemma 6: positive, simple net), its tip lies in the
// formula's element (below it along n), and it is shorter.
TEST(RbgShortTip, PlacementsMeetTheoremOnePremiseAndAreShorter) {
  std::mt19937_64 rng(7);
  int shortened = 0, placed = 0;
  for (OPoint o : {OPoint::midpoint, OPoint::p0, OPoint::below_w}) {
    ConstructionContext<B> paper, shorter;
    paper.mu = shorter.mu = E(1, 100);
    paper.o_point = shorter.o_point = o;
    paper.short_choices = false;
    for (const Piece<B>& p : random_pieces(rng, 300)) {
      for (int side = 0; side < 2; ++side) {
        const auto f = RbgConstruction<B>::frame(p, side, paper);
        if (!f) continue;
        const auto ref = RbgConstruction<B>::place_sec33_exact(*f, p, paper);
        const auto sh = RbgConstruction<B>::place_sec33_exact(*f, p, shorter);
        ASSERT_EQ(ref.has_value(), sh.has_value());
        if (!ref) continue;
        ++placed;
        if (sh->tip == ref->tip) continue;
        ++shortened;
        EXPECT_LT(short_choice::bits(sh->tip), short_choice::bits(ref->tip));
        EXPECT_LT(dot(f->axis.n, sh->tip), dot(f->axis.n, ref->tip));
        const int n = int(f->p.size()) - 1;
        std::vector<EV> net(triangle_point_count(n));
        std::vector<E> w;
        ASSERT_TRUE(RbgConstruction<B>::build_net(*f, *sh, net.data(), w));
        EXPECT_TRUE(rbg::satisfies_rbg_premise<B>(net.data(), w.data(), n, f->o));
      }
    }
  }
  EXPECT_GT(placed, 500);
  EXPECT_GT(shortened, placed / 2);
}

TEST(StraightElementExact, EqualsTheStepwiseSums) {
  std::mt19937_64 rng(3);
  for (int round = 0; round < 500; ++round) {
    E shared = random_rational(rng, 150);
    if (shared == 0) shared = 3;
    auto pt = [&]() {
      return rng() % 2 ? EV{random_rational(rng, 200), random_rational(rng, 200)}
                       : EV{random_rational(rng, 80) / shared, random_rational(rng, 80) * shared};
    };
    const EV a = pt(), b = pt(), c = rng() % 5 ? pt() : a;
    for (int n = 1; n <= 6; ++n) {
      // The formulas these replace: a + t (b - a) / n, and a + i (b - a) / n + j (c - a) / n.
      const auto edge = linear_edge<B>(a, b, n);
      EV step = (b - a) / E(n), cur = a;
      ASSERT_EQ(edge.size(), std::size_t(n + 1));
      for (int t = 1; t < n; ++t) {
        cur += step;
        ASSERT_EQ(edge[std::size_t(t)], cur);
      }
      ASSERT_EQ(edge.back(), b);
      const Vec2<Rational> ra = convert<Rational>(a), rb = convert<Rational>(b), rc = convert<Rational>(c);
      ASSERT_EQ(linear_edge_exact(PointCombination(&ra, &rb), ra, rb, n), linear_edge_sums(ra, rb, n));
      std::vector<EV> net(triangle_point_count(n)), sums(net.size());
      std::vector<Vec2<Rational>> comb(net.size());
      straight_element_interior<B>(a, b, c, n, net.data());
      straight_element_interior_exact(PointCombination(&ra, &rb, &rc), n, comb.data());
      straight_element_interior_sums(a, b, c, n, sums.data());
      const EV u = (b - a) / E(n), v = (c - a) / E(n);
      for (int i = 1; i < n; ++i)
        for (int j = 1; i + j < n; ++j) {
          const std::size_t k = bernstein_index(n, n - i - j, i);
          ASSERT_EQ(net[k], a + E(i) * u + E(j) * v);
          ASSERT_EQ(comb[k], convert<Rational>(net[k]));
          ASSERT_EQ(sums[k], net[k]);
        }
    }
  }
}

/// App. A's placements with filtered numbers: on exact frames the same
/// rationals as with Rational (so exact meshes are unchanged); on the float
/// backend's frames the same decisions (candidate, second row size) as the
/// exact placement of the frame's doubles, and doubles within LazyNumbers'
/// relative precision of that placement's nearest doubles.
TEST(RbgAppendixFiltered, EqualsTheExactPlacement) {
  std::mt19937_64 rng(17);
  int placed = 0, placed_float = 0;
  for (OPoint o : {OPoint::midpoint, OPoint::p0}) {
    ConstructionContext<B> ctx;
    ctx.mu = E(1, 100);
    ctx.o_point = o;
    for (const Piece<B>& p : random_pieces(rng, 250)) {
      for (int side = 0; side < 2; ++side)
        for (bool vis : {false, true}) {
          const auto f = RbgConstruction<B>::frame(p, side, ctx);
          if (!f) continue;
          const E w0 = B::norm(f->p.front() - f->p.back());
          const E delta = ctx.mu * (w0 * w0 / p.w_hat);
          const auto ref = rbg::place_appendix<B>(*f, delta, vis);
          const auto got = rbg::place_appendix_filtered<B>(*f, delta, vis);
          ASSERT_EQ(got.has_value(), ref.has_value());
          if (ref) {
            ++placed;
            ASSERT_EQ(got->tip, ref->tip);
            ASSERT_EQ(got->q, ref->q);
            ASSERT_EQ(got->d, ref->d);
          }
          // The float backend's frame of the same piece (its rounded numbers).
          Piece<FloatBackend> pf;
          for (const auto& v : p.c) pf.c.push_back({nearest_double(v.x), nearest_double(v.y)});
          for (const auto& w : p.w) pf.w.push_back(nearest_double(w));
          const ConstructionContext<FloatBackend> fctx{nearest_double(ctx.mu), o};
          const auto ff = RbgConstruction<FloatBackend>::frame(pf, side, fctx);
          if (!ff) continue;
          const double fw0 = FloatBackend::norm(ff->p.front() - ff->p.back());
          const double fdelta = fctx.mu * (fw0 * fw0 / nearest_double(p.w_hat));
          const auto fex = rbg::place_appendix_exactly<FloatBackend>(*ff, fdelta, vis);
          const auto fgot = rbg::place_appendix_filtered<FloatBackend>(*ff, fdelta, vis);
          ASSERT_EQ(fgot.has_value(), fex.has_value());
          if (!fex) continue;
          ++placed_float;
          ASSERT_EQ(fgot->q.size(), fex->q.size());
          auto err = [&](const Vec2<double>& a, const Vec2<double>& b) { return FloatBackend::norm(a - b) / fw0; };
          double e = err(fgot->tip, fex->tip);
          for (std::size_t i = 0; i < fex->q.size(); ++i) e = std::max(e, err(fgot->q[i], fex->q[i]));
          // Within LazyNumbers' relative precision of the coordinates (and far
          // inside the placement's margin, of order delta).
          const double size = std::max({std::fabs(fex->tip.x), std::fabs(fex->tip.y), 1e-300});
          ASSERT_LE(e * fw0, 4 * LazyNumbers::kRelativePrecision * std::max(size, FloatBackend::norm(fex->q.front())));
          ASSERT_LT(e * fw0, 1e-3 * fdelta);
        }
    }
  }
  EXPECT_GT(placed, 100);
  EXPECT_GT(placed_float, 100);
}

}  // namespace
}  // namespace bguard::test
