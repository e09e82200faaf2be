// Polynomial Bézier curve operations over any field FT, exact when FT is.
// A curve of degree n is given by its n+1 control points ("poles").
// All routines are de Casteljau / Bernstein-basis identities [Farin 2002, §5].
#pragma once

#include <cassert>
#include <utility>
#include <vector>

#include "core/vec2.hpp"

namespace bguard {

template <class FT> using Poly = std::vector<Vec2<FT>>;  ///< control points, size n+1

/// de Casteljau subdivision at parameter t: returns (left on [0,t], right on [t,1]).
/// Both halves have the degree of `c`. Exact for exact FT.
template <class FT>
std::pair<Poly<FT>, Poly<FT>> split_at(const Poly<FT>& c, const FT& t) {
  const std::size_t m = c.size();
  Poly<FT> left(m), right(m), work = c;
  const FT one_minus_t = FT(1) - t;
  for (std::size_t r = 0; r < m; ++r) {
    left[r] = work[0];
    right[m - 1 - r] = work[m - 1 - r];
    for (std::size_t i = 0; i + 1 < m - r; ++i)
      work[i] = one_minus_t * work[i] + t * work[i + 1];
  }
  return {std::move(left), std::move(right)};
}

/// Bisection at t = 1/2 (Sec. 3.2): only additions and halvings.
template <class FT>
std::pair<Poly<FT>, Poly<FT>> bisect(const Poly<FT>& c) {
  const std::size_t m = c.size();
  Poly<FT> left(m), right(m), work = c;
  const FT half = FT(1) / FT(2);
  for (std::size_t r = 0; r < m; ++r) {
    left[r] = work[0];
    right[m - 1 - r] = work[m - 1 - r];
    for (std::size_t i = 0; i + 1 < m - r; ++i) work[i] = half * (work[i] + work[i + 1]);
  }
  return {std::move(left), std::move(right)};
}

/// The sub-curve on [t0, t1] reparametrised to [0,1]; reversed when t0 > t1.
template <class FT>
Poly<FT> restrict_to(const Poly<FT>& c, const FT& t0, const FT& t1) {
  if (t0 > t1) {
    Poly<FT> r = restrict_to(c, t1, t0);
    return Poly<FT>(r.rbegin(), r.rend());
  }
  Poly<FT> right = (t0 == FT(0)) ? c : split_at(c, t0).second;
  if (t1 == FT(1)) return right;
  // On the right part, t1 maps to (t1 - t0) / (1 - t0).
  const FT s = (t1 - t0) / (FT(1) - t0);
  return split_at(right, s).first;
}

/// Degree elevation by one: n+1 points -> n+2 points, same curve.
template <class FT>
Poly<FT> elevate_once(const Poly<FT>& c) {
  const std::size_t n = c.size() - 1;
  Poly<FT> e(n + 2);
  e[0] = c[0];
  e[n + 1] = c[n];
  for (std::size_t i = 1; i <= n; ++i) {
    const FT a = FT(int(i)) / FT(int(n + 1));
    e[i] = a * c[i - 1] + (FT(1) - a) * c[i];
  }
  return e;
}

/// Degree elevation to `degree` (>= current degree).
template <class FT>
Poly<FT> elevate_to(Poly<FT> c, std::size_t degree) {
  assert(c.size() >= 1 && c.size() - 1 <= degree);
  while (c.size() - 1 < degree) c = elevate_once(c);
  return c;
}

/// Point on the curve at t (de Casteljau).
template <class FT>
Vec2<FT> evaluate(const Poly<FT>& c, const FT& t) {
  Poly<FT> work = c;
  const FT u = FT(1) - t;
  for (std::size_t r = work.size() - 1; r > 0; --r)
    for (std::size_t i = 0; i < r; ++i) work[i] = u * work[i] + t * work[i + 1];
  return work[0];
}

/// Control vectors s_i = p_{i+1} - p_i (Def. 3.1); the hodograph is n * sum s_i B_i^{n-1}.
template <class FT>
Poly<FT> control_vectors(const Poly<FT>& c) {
  Poly<FT> s;
  s.reserve(c.size() - 1);
  for (std::size_t i = 0; i + 1 < c.size(); ++i) s.push_back(c[i + 1] - c[i]);
  return s;
}

template <class To, class From>
Poly<To> convert_poly(const Poly<From>& c) {
  Poly<To> out;
  out.reserve(c.size());
  for (const auto& p : c) out.push_back(convert<To>(p));
  return out;
}

}  // namespace bguard
