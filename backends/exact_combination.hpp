// Exact small-integer combinations of a few rationals, (c_0 x_0 + ... +
// c_{K-1} x_{K-1}) / k (K <= 3, 0 <= c_i, 1 <= k; plain rational arithmetic
// beyond kMaxCoefficient), in canonical form, with the expensive gcds shared
// by all combinations of the same terms.
//
// Why (docs/design.md, "Exact speed"): the exact backend's numbers are
// canonical GMP rationals; at the sizes of rbg/exact meshes (hundreds to
// thousands of bits) a gcd costs some forty multiplications, and every mpq
// operation takes one to three. Many outputs are such combinations (a Sec.
// 3.3 net is a grid spanned by its tip and the ends of its second row; a
// straight element's points are (k a + i b + j c) / n). Per subset of terms
// this class brings them once to their least common denominator L, from the
// pairs' gcds (kept, shared by the subsets and settable by the caller:
// gcd(lcm(d_0, d_1), d_2) = lcm(gcd(d_0, d_2), gcd(d_1, d_2))), and then
// finds each value's gcd without a gcd of the value's size:
//
//   gcd(N, k L) = gcd(N, 2^a) gcd(N, k' S) gcd(N, G),  N = sum c_i X_i (L / d_i),
//
// with x_i = X_i / d_i canonical, 2^a the power of 2 in k L, k' S the odd
// primes <= kMaxCoefficient of k L with their powers there, and G the lcm
// of the large parts (primes > kMaxCoefficient) of the gcds met while
// forming L (g = gcd(d_0, d_1) and h = gcd(lcm(d_0, d_1), d_2)); G divides L.
// Proof for a prime p > kMaxCoefficient with e = v_p(L) > 0: p divides
// neither k nor any c_i > 0; if only one term i has v_p(d_i) = e, every other
// term of N is a multiple of p while c_i X_i (L / d_i) is not (p does not
// divide X_i, as x_i is canonical), so p does not divide N; if two terms have
// it, p^e divides g or h, so p^e divides G. The three factors are coprime.
// When the terms' denominators share little (the usual case) G is small and
// each value costs a division by a small number; the values of one subset
// settle gcd(N, G) together (many()).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

class RationalCombination {
 public:
  static constexpr unsigned long kMaxCoefficient = 31;

  /// Up to three terms; the pointers must outlive the object.
  RationalCombination(const Rational* x0, const Rational* x1 = nullptr, const Rational* x2 = nullptr);

  /// (c[0] x_0 + c[1] x_1 + c[2] x_2) / k, exactly the rational (canonical).
  /// Preconditions: k >= 1, c[i] = 0 for a missing term.
  Rational operator()(std::array<unsigned long, 3> c, unsigned long k) const;

  /// out[v] = (c[v] . x) / k for v < count: the values of one subset of terms
  /// settle their gcd with the subset's large common factor together, in one
  /// gcd when none of them shares a prime with it (the usual case), else one
  /// by one. The same values as operator().
  void many(const std::array<unsigned long, 3>* c, std::size_t count, unsigned long k, Rational* out) const;

  /// The gcd of terms i < j's denominators (computed once, kept); set_pair_gcd()
  /// gives it when known already (it must be that gcd).
  const mpz_class& pair_gcd(unsigned i, unsigned j) const;
  void set_pair_gcd(unsigned i, unsigned j, const mpz_class& g) { pair_gcds_[i + j - 1] = g; }

 private:
  struct Subset {
    bool ready = false;
    mpz_class lcm;                     ///< L: least common denominator of the subset's terms
    std::array<mpz_class, 3> scaled;   ///< X_i (L / d_i) for the subset's terms
    unsigned long g_twos = 0;          ///< gcd(L, M) (header comment) = 2^g_twos g_small g_big:
    mpz_class g_small;                 ///< its odd primes <= kMaxCoefficient
    mpz_class g_big;                   ///< and the rest
  };
  const Subset& subset(unsigned mask) const;

  std::array<const Rational*, 3> x_{};
  mutable std::array<Subset, 8> subsets_{};
  mutable std::array<std::optional<mpz_class>, 3> pair_gcds_{};
};

/// The same per coordinate, for points.
class PointCombination {
 public:
  PointCombination(const Vec2<Rational>* p0, const Vec2<Rational>* p1 = nullptr, const Vec2<Rational>* p2 = nullptr)
      : x_(&p0->x, p1 ? &p1->x : nullptr, p2 ? &p2->x : nullptr),
        y_(&p0->y, p1 ? &p1->y : nullptr, p2 ? &p2->y : nullptr) {}
  Vec2<Rational> operator()(std::array<unsigned long, 3> c, unsigned long k) const { return {x_(c, k), y_(c, k)}; }
  /// out[v] = (c[v] . p) / k for v < count (RationalCombination::many per coordinate).
  void many(const std::array<unsigned long, 3>* c, std::size_t count, unsigned long k, Vec2<Rational>* out) const;
  RationalCombination& x() { return x_; }
  RationalCombination& y() { return y_; }

 private:
  RationalCombination x_, y_;
};

}  // namespace bguard
