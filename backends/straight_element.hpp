// Step (5) of BG Sec. 3.4: control points of a straight-edge triangle
// (Sec. 3.3.2, Fig. 9). At most edge (a, b) carries prescribed, strictly
// monotone control points e_0 = a, ..., e_n = b (adopted from the adjacent
// guarding triangle); with k = n-i-j (paper: i toward b, j toward c):
//   p_i0 = e_i,   p_ij = (k a + i b + j c) / n  (j > 0).
// Edge control points of every mesh edge are built once and copied into the
// elements that share it, so C0 continuity is bit-exact in every backend; the
// corners are the vertices themselves.
#pragma once

#include <initializer_list>
#include <type_traits>
#include <vector>

#include "backends/backend_concept.hpp"
#include "backends/exact_combination.hpp"
#include "core/inline_rational.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// The linear (uniform) point (k a + i b + j c) / n with k = n - i - j,
/// evaluated as a + (i (b - a) + j (c - a)) / n: a coordinate shared by a, b
/// and c (an axis-parallel rectangle side) is reproduced exactly in doubles.
template <Backend B>
Vec2<typename B::FT> linear_point(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b,
                                  const Vec2<typename B::FT>& c, int n, int i, int j) {
  using FT = typename B::FT;
  const FT fi(i), fj(j), fn(n);
  return {FT(a.x + FT(fi * FT(b.x - a.x) + fj * FT(c.x - a.x)) / fn),
          FT(a.y + FT(fi * FT(b.y - a.y) + fj * FT(c.y - a.y)) / fn)};
}

/// Exact: whether every coordinate's denominator has at most `limbs` limbs.
/// Below about four limbs a gcd is cheap and plain rational sums beat the
/// combination's set-up (polynomial lattice data); both give the same numbers.
inline bool short_denominators(std::initializer_list<const Vec2<Rational>*> pts, std::size_t limbs = 4) {
  for (const auto* p : pts)
    if (mpz_size(p->x.get_den_mpz_t()) > limbs || mpz_size(p->y.get_den_mpz_t()) > limbs) return false;
  return true;
}
inline bool short_denominators(std::initializer_list<const Vec2<InlineRational>*> pts, std::size_t limbs = 4) {
  for (const auto* p : pts)
    if (p->x.denominator_limbs() > limbs || p->y.denominator_limbs() > limbs) return false;
  return true;
}

/// Exact, with plain rational arithmetic. Each point as one quotient,
/// ((n - t) a + t b) / n and (k a + i b + j c) / n: the numerators of dyadic
/// corners stay dyadic (cheap sums), and the one division by n is the only
/// non-dyadic step (a + t (b - a) / n would add n-ths at every step, each
/// sum with a full gcd). The same values.
template <class FT>
std::vector<Vec2<FT>> linear_edge_sums(const Vec2<FT>& a, const Vec2<FT>& b, int n) {
  std::vector<Vec2<FT>> pts;
  pts.reserve(std::size_t(n) + 1);
  pts.push_back(a);
  const FT fn(n);
  for (int t = 1; t < n; ++t) {
    if constexpr (std::is_same_v<FT, InlineRational>) {  // one reduction per coordinate (small_combination)
      const unsigned long w[2] = {static_cast<unsigned long>(n - t), static_cast<unsigned long>(t)};
      const InlineRational* xs[2] = {&a.x, &b.x};
      const InlineRational* ys[2] = {&a.y, &b.y};
      pts.push_back({FT::small_combination(xs, w, 2, static_cast<unsigned long>(n)),
                     FT::small_combination(ys, w, 2, static_cast<unsigned long>(n))});
      continue;
    }
    const FT s(n - t), u(t);
    pts.push_back({FT(FT(s * a.x + u * b.x) / fn), FT(FT(s * a.y + u * b.y) / fn)});
  }
  pts.push_back(b);
  return pts;
}
template <class FT>
void straight_element_interior_sums(const Vec2<FT>& a, const Vec2<FT>& b, const Vec2<FT>& c, int n, Vec2<FT>* net) {
  const FT fn(n);
  for (int i = 1; i < n; ++i)
    for (int j = 1; i + j < n; ++j) {
      if constexpr (std::is_same_v<FT, InlineRational>) {  // one reduction per coordinate (small_combination)
        const unsigned long w[3] = {static_cast<unsigned long>(n - i - j), static_cast<unsigned long>(i),
                                    static_cast<unsigned long>(j)};
        const InlineRational* xs[3] = {&a.x, &b.x, &c.x};
        const InlineRational* ys[3] = {&a.y, &b.y, &c.y};
        net[bernstein_index(n, n - i - j, i)] = {FT::small_combination(xs, w, 3, static_cast<unsigned long>(n)),
                                                 FT::small_combination(ys, w, 3, static_cast<unsigned long>(n))};
        continue;
      }
      const FT k(n - i - j), fi(i), fj(j);
      net[bernstein_index(n, n - i - j, i)] = {FT(FT(k * a.x + fi * b.x + fj * c.x) / fn),
                                               FT(FT(k * a.y + fi * b.y + fj * c.y) / fn)};
    }
}

/// Exact: the uniform points ((n - t) a + t b) / n of the edge a -> b from a
/// combination of (a, b), and the interior points (k a + i b + j c) / n of a
/// straight element from a combination of (a, b, c) (exact_combination.hpp;
/// the pipeline shares the pairs' gcds between an edge and its triangles).
inline std::vector<Vec2<Rational>> linear_edge_exact(const PointCombination& ab, const Vec2<Rational>& a,
                                                     const Vec2<Rational>& b, int n) {
  std::vector<Vec2<Rational>> pts(std::size_t(n) + 1);
  pts.front() = a;
  pts.back() = b;
  if (n < 2) return pts;
  const unsigned long un = static_cast<unsigned long>(n);
  std::vector<std::array<unsigned long, 3>> c;
  for (unsigned long t = 1; t < un; ++t) c.push_back({un - t, t, 0});
  ab.many(c.data(), c.size(), un, pts.data() + 1);
  return pts;
}
inline void straight_element_interior_exact(const PointCombination& abc, int n, Vec2<Rational>* net) {
  if (n < 3) return;
  const unsigned long un = static_cast<unsigned long>(n);
  std::vector<std::array<unsigned long, 3>> c;
  for (unsigned long i = 1; i < un; ++i)
    for (unsigned long j = 1; i + j < un; ++j) c.push_back({un - i - j, i, j});
  std::vector<Vec2<Rational>> v(c.size());
  abc.many(c.data(), c.size(), un, v.data());
  for (std::size_t t = 0; t < c.size(); ++t) net[bernstein_index(n, int(c[t][0]), int(c[t][1]))] = std::move(v[t]);
}

/// Uniform control points of the straight edge a -> b (n+1 points); the end
/// points are a and b themselves, not recomputed.
template <Backend B>
std::vector<Vec2<typename B::FT>> linear_edge(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b, int n) {
  std::vector<Vec2<typename B::FT>> pts;
  pts.reserve(std::size_t(n) + 1);
  pts.push_back(a);
  if constexpr (std::is_same_v<typename B::FT, double>) {
    for (int t = 1; t < n; ++t) pts.push_back(linear_point<B>(a, b, a, n, t, 0));
  } else {
    if (short_denominators({&a, &b})) return linear_edge_sums(a, b, n);
    // Long denominators: the combination over GMP rationals (same numbers).
    const Vec2<Rational> ra = convert<Rational>(a), rb = convert<Rational>(b);
    pts.clear();
    for (const auto& p : linear_edge_exact(PointCombination(&ra, &rb), ra, rb, n))
      pts.push_back({typename B::FT(p.x), typename B::FT(p.y)});
    return pts;
  }
  pts.push_back(b);
  return pts;
}

/// Fills the interior (j > 0, away from edge ab) of a straight element whose
/// edge points are already in `net` (layout of core/mesh.hpp, corners a, b, c).
/// Only points with all three Bernstein indices > 0 are written.
template <Backend B>
void straight_element_interior(const Vec2<typename B::FT>& a, const Vec2<typename B::FT>& b,
                               const Vec2<typename B::FT>& c, int n, Vec2<typename B::FT>* net) {
  using FT = typename B::FT;
  if (n < 3) return;  // no interior points
  if constexpr (std::is_same_v<FT, double>) {
    for (int i = 1; i < n; ++i)        // paper i toward b
      for (int j = 1; i + j < n; ++j)  // paper j toward c, k = n-i-j > 0
        net[bernstein_index(n, n - i - j, i)] = linear_point<B>(a, b, c, n, i, j);
  } else if (short_denominators({&a, &b, &c})) {
    straight_element_interior_sums(a, b, c, n, net);
  } else {
    // Long denominators: the combination over GMP rationals (same numbers).
    const Vec2<Rational> ra = convert<Rational>(a), rb = convert<Rational>(b), rc = convert<Rational>(c);
    std::vector<Vec2<Rational>> tmp(triangle_point_count(n));
    straight_element_interior_exact(PointCombination(&ra, &rb, &rc), n, tmp.data());  // (k a + i b + j c) / n
    for (int i = 1; i < n; ++i)
      for (int j = 1; i + j < n; ++j) {
        const std::size_t k = bernstein_index(n, n - i - j, i);
        net[k] = {FT(tmp[k].x), FT(tmp[k].y)};
      }
  }
}

}  // namespace bguard
