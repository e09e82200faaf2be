// Steps (4) and (5) of the float backend when a rounded net fails its
// premise (BG Prop. 3.9; RBG Theorem 1 via Lemmas 4-6): the element is
// constructed exactly from the same doubles (the exact backend's numbers and
// construction) and rounded to nearest; the rounded net is checked with the
// exact predicates, and when it fails the premise (a sufficient condition
// only) the det J certificate of the verifier decides (float_fallback.hpp).
// A step fails only when the exact net, rounded to doubles, is certified
// irregular (or cannot be decided), and the message says that.
//
// What stays fixed: everything the element shares with the mesh, i.e. the
// curve's control points (row 0, the piece's doubles), the tip (a mesh
// vertex) and, for the rbg constructions, the second row and the rows'
// direction of the placement (the net is completed exactly from them).
#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include "backends/construction_bg.hpp"
#include "backends/construction_rbg.hpp"
#include "backends/float_backend.hpp"
#include "backends/float_fallback.hpp"
#include "backends/net_sectors.hpp"
#include "backends/straight_element.hpp"

namespace bguard {

template <class C>
struct ExactConstructionOf;
template <Backend B>
struct ExactConstructionOf<BgConstruction<B>> {
  using type = BgConstruction<ExactBackend>;
};
template <Backend B, ConstructionId Id>
struct ExactConstructionOf<RbgConstruction<B, Id>> {
  using type = RbgConstruction<ExactBackend, Id>;
};

namespace detail {

/// Premise failed on a rounded exact net: the det J certificate decides.
inline std::string certify_rounded_net(const Vec2<double>* net, const double* weights, int n, const char* premise) {
  std::string where;
  // det J has degree 2n-2 (3n-3): at degree 20 the certificate takes about a
  // second per element, at degree 160 about half a minute (the verifier's).
  if (n > float_fallback::kMaxCertifiedDegree)
    return std::string("constructed exactly from its doubles and rounded to nearest, its net fails ") + premise +
           " (det J is not certified above degree 24 in the mesher; bguard verify decides it)";
  const int cert = float_fallback::det_certificate(net, weights, n, where);
  if (cert > 0) {
    ++fallback_stats().det_certified;
    return "";
  }
  return std::string("constructed exactly from its doubles and rounded to nearest, its net fails ") + premise +
         " and is " + (cert < 0 ? "certified irregular: " : "not certified either way: ") + where;
}

}  // namespace detail

/// Float step (4), side `side` of piece `p` (the guarding triangle whose
/// double net failed): writes the rounded exact net (and weights, when
/// given) and returns "" or what was measured.
template <class C>
std::string exact_curved_element(const Piece<FloatBackend>& p, int side, const ConstructionContext<FloatBackend>& ctx,
                                 Vec2<double>* net, double* weights, int n) {
  using E = ExactBackend;
  using Ce = typename ExactConstructionOf<C>::type;
  ++fallback_stats().nets;
  Piece<E> e;
  e.curve = p.curve;
  e.depth = p.depth;
  e.s0 = p.s0;
  e.s1 = p.s1;
  e.c = convert_poly<E::FT>(p.c);
  for (double w : p.w) e.w.push_back(rational_from_double(w));
  e.guard_left = p.guard_left;
  e.guard_right = p.guard_right;
  e.w_hat = rational_from_double(p.w_hat);
  ConstructionContext<E> ectx;
  ectx.mu = rational_from_double(ctx.mu);
  ectx.o_point = ctx.o_point;
  const Vec2<E::FT> tip = convert<E::FT>(p.tip[std::size_t(side)]);
  Vec2<double> o{};
  if constexpr (C::id == ConstructionId::bg) {
    // Sec. 3.3.1 in exact numbers: the exact axis of the piece's doubles, the double tip.
    const auto ax = curve_axis<E>(e.c);
    if (!ax) return "constructed exactly from its doubles, the piece is not guardable (Def. 3.1)";
    SideGuard<E>& g = side == 0 ? e.left : e.right;
    g.axis = *ax;
    if (side == 1) {
      g.axis.s_minus = -ax->s_minus;
      g.axis.s_plus = -ax->s_plus;
      g.axis.d = -ax->d;
      g.axis.n = -ax->n;
    }
    g.o = tip;
  } else {
    const auto& kept = p.placement[std::size_t(side)];
    if (!kept) return "has no placement kept from step (1) or (2) to construct exactly";
    SidePlacement<E::FT> pl;
    pl.tip = tip;
    for (const auto& q : kept->q) pl.q.push_back(convert<E::FT>(q));
    if (kept->rows) pl.rows = convert<E::FT>(*kept->rows);
    pl.sec33 = false;  // completed by the line intersections of Theorem 1 (conditions 4, 5)
    pl.q_complete = true;
    pl.d = convert<E::FT>(kept->d);
    pl.o = convert<E::FT>(kept->o);
    pl.mu = ectx.mu;
    pl.o_point = int(ctx.o_point);
    e.placement[std::size_t(side)] = std::move(pl);
    o = kept->o;
  }
  const std::size_t m = triangle_point_count(n);
  std::vector<Vec2<E::FT>> en(m);
  std::vector<E::FT> ew(m, E::FT(1));
  if (std::string why = Ce::element(e, side, ectx, en.data(), ew.data(), false); !why.empty())
    return "constructed exactly from its doubles, " + why;
  std::vector<double> w(m, 1.0);
  for (std::size_t k = 0; k < m; ++k) {
    net[k] = convert<double>(en[k]);
    w[k] = ew[k].nearest();
  }
  if (weights) std::copy(w.begin(), w.end(), weights);
  if constexpr (C::id == ConstructionId::bg) {
    if (satisfies_prop39<FloatBackend>(net, n)) return "";
    // The paper's second row can be unrepresentable in doubles (its gaps
    // halve along L, curved_element.hpp): the same construction with the
    // gaps shared evenly, exactly, rounded.
    std::vector<Vec2<E::FT>> spread(m);
    const SideGuard<E>& g = side == 0 ? e.left : e.right;
    if (curved_element_net<E>(side == 0 ? e.c : reversed(e.c), g, spread.data(), RowPoints::spread)) {
      std::vector<Vec2<double>> rounded(m);
      for (std::size_t k = 0; k < m; ++k) rounded[k] = convert<double>(spread[k]);
      if (satisfies_prop39<FloatBackend>(rounded.data(), n)) {
        std::copy(rounded.begin(), rounded.end(), net);
        return "";
      }
    }
    return detail::certify_rounded_net(net, nullptr, n, "the Prop. 3.9 premise");
  } else {
    if (rbg::satisfies_rbg_premise<FloatBackend>(net, w.data(), n, o)) return "";
    return detail::certify_rounded_net(net, weights ? w.data() : nullptr, n,
                                       "the premise of RBG Theorem 1 (Lemma 4 sectors, Lemma 6 orientation and simple boundary)");
  }
}

/// Float step (5): a straight element (corners a, b, c; its edges already in
/// `net`, shared with its neighbours) whose double interior failed the
/// Prop. 3.9 premise: the interior points (k a + i b + j c) / n exactly,
/// rounded to nearest; "" or what was measured.
inline std::string exact_straight_element(const Vec2<double>& a, const Vec2<double>& b, const Vec2<double>& c, int n,
                                          Vec2<double>* net) {
  ++fallback_stats().nets;
  const Vec2<Rational> ea = convert<Rational>(a), eb = convert<Rational>(b), ec = convert<Rational>(c);
  const std::size_t m = triangle_point_count(n);
  std::vector<Vec2<Rational>> en(m);
  straight_element_interior_sums(ea, eb, ec, n, en.data());
  for (int i = 1; i < n; ++i)
    for (int j = 1; i + j < n; ++j) {
      const std::size_t k = bernstein_index(n, n - i - j, i);
      net[k] = convert<double>(en[k]);
    }
  if (satisfies_prop39<FloatBackend>(net, n)) return "";
  return detail::certify_rounded_net(net, nullptr, n, "the Prop. 3.9 premise");
}

}  // namespace bguard
