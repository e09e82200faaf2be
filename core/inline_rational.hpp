// An exact rational with inline 128-bit storage and GMP as the fallback
// (issue 10): the exact backend's number type.
//
// Why: after the short free choices (backends/short_choices.hpp) the exact
// backend's numbers are small -- on a 1,000-curve C instance the written
// numerators and denominators average 40 bits, the largest ~240 -- but every
// mpq_class operation still pays for GMP's general code: a heap limb per
// construction (mpq_init allocates the denominator, a move re-initialises the
// source), and a gcd call per sum or product. Profiled, GMP and the allocator
// were two thirds of the exact pipeline. Here a value whose reduced numerator
// and denominator are below 2^126 lives in two __int128 words, sums and
// products are Knuth's reduced-fraction formulas (TAOCP 4.5.1) in 128-bit
// arithmetic with overflow checks, and only a result that does not fit falls
// back to an mpq_class on the heap (and comes back inline when it fits
// again). Values are always canonical (gcd 1, positive denominator), so the
// numbers -- and the meshes -- are identical to mpq_class arithmetic.
#pragma once

#include <gmpxx.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

/// An enclosure [lo, hi] of q in doubles, consecutive doubles when q is not
/// one: mpq_get_d truncates toward zero, so q lies between that double and
/// its neighbour away from zero (CGAL's MPFR enclosure, about ten times the
/// cost, only beyond 1e300). Shared by the exact backend's numbers and the
/// input checks' interval filters. Not a point interval for a q that is a
/// double (callers that want one test that first).
std::pair<double, double> truncation_interval(const Rational& q);


class InlineRational {
 public:
  using i128 = __int128;
  using u128 = unsigned __int128;

  InlineRational() noexcept = default;
  InlineRational(int v) noexcept : n_(v) {}
  InlineRational(long v) noexcept : n_(v) {}
  InlineRational(long long v) noexcept : n_(v) {}
  InlineRational(unsigned v) noexcept : n_(v) {}
  InlineRational(unsigned long v) noexcept : n_(v) {}
  /// num / den (den != 0), reduced.
  InlineRational(long num, long den) : InlineRational(canonical(num, den)) {}
  /// The exact value of a finite double (a double is a dyadic rational).
  InlineRational(double v);
  InlineRational(const Rational& q) { assign(q); }
  InlineRational(Rational&& q) { assign(std::move(q)); }
  /// An expression of gmpxx (e.g. a + b of two mpq_class) evaluated first.
  template <class T, class U>
  InlineRational(const __gmp_expr<T, U>& e) : InlineRational(Rational(e)) {}

  InlineRational(const InlineRational& o) : n_(o.n_), d_(o.d_), big_(o.big_ ? new Rational(*o.big_) : nullptr) {}
  InlineRational(InlineRational&& o) noexcept : n_(o.n_), d_(o.d_), big_(o.big_) { o.big_ = nullptr; }
  InlineRational& operator=(const InlineRational& o) {
    if (this == &o) return *this;
    if (o.big_) {
      if (big_) *big_ = *o.big_;
      else big_ = new Rational(*o.big_);
    } else {
      release();
      n_ = o.n_;
      d_ = o.d_;
    }
    return *this;
  }
  InlineRational& operator=(InlineRational&& o) noexcept {
    std::swap(n_, o.n_);
    std::swap(d_, o.d_);
    std::swap(big_, o.big_);
    return *this;
  }
  ~InlineRational() { delete big_; }

  /// The value as a GMP rational.
  Rational rational() const;
  /// Sets q to the value in place, reusing q's limbs (no temporary: a moved
  /// mpq_class re-initialises, i.e. allocates, its source).
  void assign_to(Rational& q) const;
  /// Whether the value is held inline (for tests and statistics).
  bool is_inline() const { return big_ == nullptr; }
  /// Bits of the longer of numerator and denominator (without converting).
  std::size_t bits() const;
  /// Bits of |numerator| (0 for 0) and of the denominator, as mpz_sizeinbase(., 2) (without converting).
  std::size_t numerator_bits() const;
  std::size_t denominator_bits() const;
  /// 64-bit limbs of the denominator (without converting; at most 2 inline).
  std::size_t denominator_limbs() const;

  /// Whether the value is exactly a double (an inline dyadic with a numerator
  /// below 2^53: the short choices' numbers), and if so that double. The
  /// exact backend's predicates then decide in doubles (predicates.cpp).
  bool exact_double(double& out) const noexcept {
    if (big_) return false;
    constexpr i128 lim = i128(1) << 53;
    if (n_ >= lim || n_ <= -lim || (d_ & (d_ - 1)) != 0) return false;
    const auto lo = static_cast<std::uint64_t>(d_), hi = static_cast<std::uint64_t>(d_ >> 64);
    const int e = lo ? __builtin_ctzll(lo) : 64 + __builtin_ctzll(hi);  // d_ = 2^e, e <= 125
    // 2^-e as a double from its bits (normal: e <= 125 < 1022), then one exact product.
    const double scale = std::bit_cast<double>(std::uint64_t(1023 - e) << 52);
    out = double(static_cast<std::int64_t>(n_)) * scale;
    return true;
  }
  /// A hash of the value: equal values (canonical, whichever representation) hash equally.
  std::size_t hash() const noexcept {
    if (big_) return big_hash();
    const auto mix = [](u128 v) {
      return std::uint64_t(v) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(v >> 64) * 0xC2B2AE3D27D4EB4Full;
    };
    return std::size_t(mix(u128(n_)) ^ (mix(u128(d_)) >> 1));
  }
  /// An approximating double (display, filters); nearest() when exactness matters.
  double get_d() const;
  /// The double nearest to the value, ties to even (core/rational.hpp nearest_double).
  double nearest() const;
  /// An enclosing double interval [lo, hi] of the value.
  std::pair<double, double> interval() const;

  int sign() const {
    if (big_) return sgn(*big_);
    return n_ > 0 ? 1 : (n_ < 0 ? -1 : 0);
  }
  friend int sgn(const InlineRational& a) { return a.sign(); }
  friend int cmp(const InlineRational& a, const InlineRational& b) { return compare(a, b); }
  static int compare(const InlineRational& a, const InlineRational& b);

  friend InlineRational operator+(const InlineRational& a, const InlineRational& b) {
    InlineRational r;
    if (!a.big_ && !b.big_ && add_inline(a.n_, a.d_, b.n_, b.d_, r)) return r;
    return slow(a, b, '+');
  }
  friend InlineRational operator-(const InlineRational& a, const InlineRational& b) {
    InlineRational r;
    if (!a.big_ && !b.big_ && add_inline(a.n_, a.d_, -b.n_, b.d_, r)) return r;
    return slow(a, b, '-');
  }
  friend InlineRational operator*(const InlineRational& a, const InlineRational& b) {
    InlineRational r;
    if (!a.big_ && !b.big_ && mul_inline(a.n_, a.d_, b.n_, b.d_, r)) return r;
    return slow(a, b, '*');
  }
  /// Precondition: b != 0 (as for mpq_class).
  friend InlineRational operator/(const InlineRational& a, const InlineRational& b) {
    InlineRational r;
    if (!a.big_ && !b.big_ && b.n_ != 0) {
      // a / b = a * (b.d / b.n), the sign moved to the numerator.
      const i128 bn = b.n_ < 0 ? -i128(b.d_) : i128(b.d_);
      const i128 bd = b.n_ < 0 ? -b.n_ : b.n_;
      if (mul_inline(a.n_, a.d_, bn, bd, r)) return r;
    }
    return slow(a, b, '/');
  }
  friend InlineRational operator-(const InlineRational& a) {
    if (a.big_) return InlineRational(Rational(-*a.big_));
    InlineRational r;
    r.n_ = -a.n_;
    r.d_ = a.d_;
    return r;
  }
  friend InlineRational operator+(const InlineRational& a) { return a; }
  friend InlineRational abs(const InlineRational& a) { return a.sign() < 0 ? -a : a; }

  InlineRational& operator+=(const InlineRational& b) { return *this = *this + b; }
  InlineRational& operator-=(const InlineRational& b) { return *this = *this - b; }
  InlineRational& operator*=(const InlineRational& b) { return *this = *this * b; }
  InlineRational& operator/=(const InlineRational& b) { return *this = *this / b; }

  friend bool operator==(const InlineRational& a, const InlineRational& b) {
    if (!a.big_ && !b.big_) return a.n_ == b.n_ && a.d_ == b.d_;
    return compare(a, b) == 0;
  }
  friend bool operator!=(const InlineRational& a, const InlineRational& b) { return !(a == b); }
  friend bool operator<(const InlineRational& a, const InlineRational& b) { return compare(a, b) < 0; }
  friend bool operator>(const InlineRational& a, const InlineRational& b) { return compare(a, b) > 0; }
  friend bool operator<=(const InlineRational& a, const InlineRational& b) { return compare(a, b) <= 0; }
  friend bool operator>=(const InlineRational& a, const InlineRational& b) { return compare(a, b) >= 0; }

  /// Inline magnitudes stay below 2^126, so that negation, a sum of two and
  /// the sign-moved divisor never overflow an __int128.
  static constexpr i128 kLimit = i128(1) << 126;

  static u128 gcd(u128 a, u128 b);
  /// (c[0] q[0] + ... + c[k-1] q[k-1]) / m for small non-negative integer
  /// weights c and a divisor m > 0: the uniform points of straight edges and
  /// elements (BG Sec. 3.3.2, (k a + i b + j c) / n). The same canonical value
  /// as the chain of sums, products and the quotient, but inline operands
  /// share one common denominator and the result takes one gcd, where the
  /// chain takes a gcd and several 128-bit divisions per operation (callgrind:
  /// most of step 5 on exact C and D 1,000).
  static InlineRational small_combination(const InlineRational* const* q, const unsigned long* c, int k,
                                          unsigned long m);
  /// The rational with the smallest denominator strictly between lo < hi
  /// (core/rational.hpp simplest_between(), the same value).
  static InlineRational simplest_between(const InlineRational& lo, const InlineRational& hi);

 private:
  i128 n_ = 0;  // inline value n_ / d_ (when big_ is null): gcd 1, d_ > 0
  i128 d_ = 1;
  Rational* big_ = nullptr;

  static Rational canonical(long num, long den) {
    Rational q(num, den);
    q.canonicalize();
    return q;
  }
  void release() noexcept {
    delete big_;
    big_ = nullptr;
  }
  void assign(const Rational& q);
  void assign(Rational&& q);
  static InlineRational slow(const InlineRational& a, const InlineRational& b, char op);
  std::size_t big_hash() const noexcept;
  /// num / den reduced (den > 0, both inline): the tail of small_combination()'s paths.
  static InlineRational reduced(i128 num, i128 den);
  /// The value as an mpq: the heap value itself, or `tmp` set to the inline one.
  mpq_srcptr mpq(mpq_ptr tmp) const;
  /// A canonical mpq as an InlineRational (inline when it fits).
  static InlineRational from_mpq(mpq_srcptr q);

  static bool fits(i128 v) { return v < kLimit && v > -kLimit; }
  /// v / g for a divisor g > 0 of v. Most divisors here are 1 (coprime
  /// operands) or powers of two (dyadic denominators): those need no
  /// 128-bit division (a libgcc __divti3 call, 6.5 % of exact D 1,000's
  /// pipeline in callgrind). The quotient is exact, so an arithmetic shift
  /// gives it for either sign.
  [[gnu::always_inline]] static i128 div_exact(i128 v, i128 g) {  // GCC kept it a call otherwise
    if (g == 1) return v;
    if ((g & (g - 1)) == 0) {
      const auto lo = static_cast<std::uint64_t>(g);
      return v >> (lo ? __builtin_ctzll(lo) : 64 + __builtin_ctzll(static_cast<std::uint64_t>(g >> 64)));
    }
    if (v == std::int64_t(v) && g == std::int64_t(g)) return std::int64_t(v) / std::int64_t(g);
    return v / g;
  }
  static bool mul_fits(i128 a, i128 b, i128& out) { return !__builtin_mul_overflow(a, b, &out) && fits(out); }
  static i128 iabs(i128 v) { return v < 0 ? -v : v; }

  /// Knuth's sum of reduced fractions n1/d1 + n2/d2 (TAOCP 4.5.1): with
  /// g = gcd(d1, d2), t = n1 (d2/g) + n2 (d1/g) and g2 = gcd(t, g) the sum is
  /// (t/g2) / ((d1/g)(d2/g2)), already reduced. False on overflow.
  static bool add_inline(i128 n1, i128 d1, i128 n2, i128 d2, InlineRational& r) {
    if (d1 == d2) {
      const i128 t = n1 + n2;  // |n1|, |n2| < 2^126: no overflow
      if (!fits(t)) return false;
      if (d1 == 1 || t == 0) {
        r.n_ = t;
        r.d_ = t == 0 ? 1 : d1;
        return true;
      }
      const i128 g = i128(gcd(u128(iabs(t)), u128(d1)));
      r.n_ = div_exact(t, g);
      r.d_ = div_exact(d1, g);
      return true;
    }
    if (d1 == 1 || d2 == 1) {  // an integer plus a fraction: already reduced
      const i128 f = d1 == 1 ? n1 : n2, q = d1 == 1 ? n2 : n1, d = d1 == 1 ? d2 : d1;
      i128 p;
      if (!mul_fits(f, d, p) || !fits(p + q)) return false;
      r.n_ = p + q;
      r.d_ = d;
      return true;
    }
    const i128 g = i128(gcd(u128(d1), u128(d2)));
    const i128 e1 = div_exact(d1, g), e2 = div_exact(d2, g);
    i128 a, b, dd;
    if (!mul_fits(n1, e2, a) || !mul_fits(n2, e1, b) || !fits(a + b)) return false;
    const i128 t = a + b;
    if (t == 0) {
      r.n_ = 0;
      r.d_ = 1;
      return true;
    }
    const i128 g2 = g == 1 ? 1 : i128(gcd(u128(iabs(t)), u128(g)));
    if (!mul_fits(e1, div_exact(d2, g2), dd)) return false;
    r.n_ = div_exact(t, g2);
    r.d_ = dd;
    return true;
  }
  /// (n1/d1)(n2/d2) with the cross gcds removed first: reduced. False on overflow.
  static bool mul_inline(i128 n1, i128 d1, i128 n2, i128 d2, InlineRational& r) {
    if (n1 == 0 || n2 == 0) {
      r.n_ = 0;
      r.d_ = 1;
      return true;
    }
    const i128 g1 = d2 == 1 ? 1 : i128(gcd(u128(iabs(n1)), u128(d2)));
    const i128 g2 = d1 == 1 ? 1 : i128(gcd(u128(iabs(n2)), u128(d1)));
    i128 n, d;
    if (!mul_fits(div_exact(n1, g1), div_exact(n2, g2), n) || !mul_fits(div_exact(d1, g2), div_exact(d2, g1), d))
      return false;
    r.n_ = n;
    r.d_ = d;
    return true;
  }
};

/// Whether T is one of bguard's exact number types (the exact backend's
/// working numbers or the mesh's GMP rationals): the exact code paths.
template <class T>
inline constexpr bool is_exact_number_v = std::is_same_v<T, Rational> || std::is_same_v<T, InlineRational>;

inline double to_double(const InlineRational& q) { return q.get_d(); }
inline double nearest_double(const InlineRational& q) { return q.nearest(); }
inline std::string rational_to_string(const InlineRational& q) { return rational_to_string(q.rational()); }

// number_cast (core/vec2.hpp): exact between the rational types, nearest into double.
template <> inline double number_cast<double, InlineRational>(const InlineRational& v) { return v.nearest(); }
template <> inline Rational number_cast<Rational, InlineRational>(const InlineRational& v) { return v.rational(); }

}  // namespace bguard
