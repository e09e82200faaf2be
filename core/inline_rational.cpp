// InlineRational's GMP side: conversions and the fallback operations
// (inline_rational.hpp says why the type exists).
#include "core/inline_rational.hpp"

#include <CGAL/mpq_class.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cfloat>
#include <climits>
#include <stdexcept>
#include <cmath>

namespace bguard {

namespace {

using i128 = InlineRational::i128;
using u128 = InlineRational::u128;

int ctz128(u128 v) {
  const auto lo = static_cast<std::uint64_t>(v);
  return lo ? __builtin_ctzll(lo) : 64 + __builtin_ctzll(static_cast<std::uint64_t>(v >> 64));
}

/// Binary gcd (Stein), the swap as min / |difference| so that the loop has
/// no unpredictable branch.
std::uint64_t gcd64(std::uint64_t a, std::uint64_t b) {
  if (a == 0) return b;
  if (b == 0) return a;
  // Very unequal sizes (a division by a small integer such as the degree n
  // of a straight element's points): one Euclid step first, since Stein's
  // loop would take a step per bit of the difference in length.
  if (a > b) {
    if ((a >> 8) > b && (a %= b) == 0) return b;
  } else if ((b >> 8) > a && (b %= a) == 0) {
    return a;
  }
  const int shift = __builtin_ctzll(a | b);
  a >>= __builtin_ctzll(a);
  b >>= __builtin_ctzll(b);
  // The same for the odd parts: a divisor n 2^k (a uniform point's
  // denominator over dyadic corners, straight_element.hpp) is large but its
  // odd part n is small; Stein's loop on it would shed about a bit per step.
  if (a > b) {
    if ((a >> 8) > b) {
      if ((a %= b) == 0) return b << shift;
      a >>= __builtin_ctzll(a);
    }
  } else if ((b >> 8) > a) {
    if ((b %= a) == 0) return a << shift;
    b >>= __builtin_ctzll(b);
  }
  while (a != b) {  // both odd
    const std::uint64_t lo = a < b ? a : b;
    const std::uint64_t diff = a < b ? b - a : a - b;  // even, > 0
    a = lo;
    b = diff >> __builtin_ctzll(diff);
  }
  return a << shift;
}

/// |v| < 2^126 into an mpz (two 64-bit limbs at most; no allocation once
/// the mpz has two limbs).
void set_mpz(mpz_t z, i128 v) {
  static_assert(sizeof(mp_limb_t) == sizeof(std::uint64_t), "64-bit GMP limbs");
  const u128 m = v < 0 ? u128(-v) : u128(v);
  const auto lo = static_cast<mp_limb_t>(m), hi = static_cast<mp_limb_t>(m >> 64);
  if (hi == 0) {
    mpz_set_ui(z, lo);
  } else {
    mp_limb_t* d = mpz_limbs_write(z, 2);
    d[0] = lo;
    d[1] = hi;
    mpz_limbs_finish(z, 2);
  }
  if (v < 0) mpz_neg(z, z);
}

/// An mpz below 2^126 in magnitude as an __int128 (false if it is not).
bool get_i128(mpz_srcptr z, i128& out) {
  const std::size_t n = mpz_size(z);
  if (n > 2) return false;
  const u128 m = n == 0 ? 0 : (n == 1 ? u128(mpz_getlimbn(z, 0)) : (u128(mpz_getlimbn(z, 1)) << 64) | mpz_getlimbn(z, 0));
  if (m >= (u128(1) << 126)) return false;
  out = mpz_sgn(z) < 0 ? -i128(m) : i128(m);
  return true;
}

/// Per-thread GMP scratch for the fallback operations: operands and result
/// reuse their limbs, so a fallback whose result fits inline again
/// allocates nothing.
struct Scratch {
  mpq_t a, b, r;
  Scratch() { mpq_init(a), mpq_init(b), mpq_init(r); }
  ~Scratch() { mpq_clear(a), mpq_clear(b), mpq_clear(r); }
};
thread_local Scratch scratch;

/// Widens [q, q] by k ulps on each side.
std::pair<double, double> widen(double q, int k) {
  // Far from 0 and from the overflow threshold, k ulps towards an infinity
  // or towards 0 are k steps of the bit pattern (the doubles of one sign are
  // ordered as their patterns): the same interval as k nextafter() calls,
  // which cost 11 % of rbg/exact on rational D (callgrind).
  if (const double a = std::fabs(q); a > 1e-300 && a < 1e300) {
    const auto b = std::bit_cast<std::uint64_t>(q);
    const auto up = std::bit_cast<double>(b + std::uint64_t(k)), down = std::bit_cast<double>(b - std::uint64_t(k));
    return q > 0 ? std::make_pair(down, up) : std::make_pair(up, down);
  }
  double lo = q, hi = q;
  for (int i = 0; i < k; ++i) {
    lo = std::nextafter(lo, -HUGE_VAL);
    hi = std::nextafter(hi, HUGE_VAL);
  }
  return {lo, hi};
}

}  // namespace

u128 InlineRational::gcd(u128 a, u128 b) {
  if (a == 0) return b;
  if (b == 0) return a;
  // A power of two (a dyadic denominator, the common case): the gcd is the
  // smaller power of two dividing both.
  if ((b & (b - 1)) == 0 || (a & (a - 1)) == 0) return u128(1) << std::min(ctz128(a), ctz128(b));
  if ((a >> 64) == 0 && (b >> 64) == 0) return gcd64(std::uint64_t(a), std::uint64_t(b));
  // One operand below 2^64: one Euclid step (a 128-by-64-bit remainder) leaves two 64-bit operands.
  if (a < b) std::swap(a, b);
  if ((b >> 64) == 0) return gcd64(std::uint64_t(b), std::uint64_t(a % b));
  const int shift = ctz128(a | b);
  a >>= ctz128(a);
  do {
    b >>= ctz128(b);
    if (a > b) std::swap(a, b);
    b -= a;
    if ((a >> 64) == 0 && (b >> 64) == 0) return u128(gcd64(std::uint64_t(a), std::uint64_t(b))) << shift;
  } while (b != 0);
  return a << shift;
}

InlineRational::InlineRational(double v) {
  if (!std::isfinite(v)) throw std::domain_error("InlineRational: not a finite double");
  if (v == 0) return;
  int e = 0;
  const double m = std::frexp(v, &e);  // v = m 2^e, 0.5 <= |m| < 1
  i128 mant = i128(std::ldexp(m, 53));  // exact: 53 bits
  e -= 53;
  if (e >= 0) {
    if (e <= 72) {
      n_ = mant << e;
      return;
    }
  } else {
    const int tz = std::min(ctz128(u128(mant < 0 ? -mant : mant)), -e);
    mant >>= tz;
    e += tz;
    if (-e <= 125) {
      n_ = mant;
      d_ = i128(1) << -e;
      return;
    }
  }
  big_ = new Rational(rational_from_double(v));
}

void InlineRational::assign(const Rational& q) {
  i128 n, d;
  if (get_i128(q.get_num_mpz_t(), n) && get_i128(q.get_den_mpz_t(), d)) {
    n_ = n;
    d_ = d;
    return;
  }
  big_ = new Rational(q);
}

void InlineRational::assign(Rational&& q) {
  i128 n, d;
  if (get_i128(q.get_num_mpz_t(), n) && get_i128(q.get_den_mpz_t(), d)) {
    n_ = n;
    d_ = d;
    return;
  }
  big_ = new Rational(std::move(q));
}

std::size_t InlineRational::big_hash() const noexcept {
  InlineRational r;
  if (get_i128(big_->get_num_mpz_t(), r.n_) && get_i128(big_->get_den_mpz_t(), r.d_)) return r.hash();  // fits after all
  std::size_t h = std::size_t(mpz_sgn(big_->get_num_mpz_t()));
  for (mpz_srcptr z : {big_->get_num_mpz_t(), big_->get_den_mpz_t()})
    for (std::size_t i = 0; i < mpz_size(z); ++i) h = (h ^ std::size_t(mpz_getlimbn(z, i))) * 0x100000001B3ull;
  return h;
}

Rational InlineRational::rational() const {
  Rational q;
  assign_to(q);
  return q;
}

void InlineRational::assign_to(Rational& q) const {
  if (big_) {
    q = *big_;
    return;
  }
  if (n_ >= LONG_MIN && n_ <= LONG_MAX && d_ <= i128(ULONG_MAX)) {
    mpq_set_si(q.get_mpq_t(), long(n_), static_cast<unsigned long>(d_));  // canonical already
    return;
  }
  set_mpz(q.get_num_mpz_t(), n_);
  set_mpz(q.get_den_mpz_t(), d_);
}

double InlineRational::get_d() const {
  if (big_) return big_->get_d();
  return double(n_) / double(d_);
}

namespace {
/// Bits of m (0 for 0).
std::size_t width128(u128 m) {
  const auto hi = static_cast<std::uint64_t>(m >> 64), lo = static_cast<std::uint64_t>(m);
  if (hi) return 128 - std::size_t(__builtin_clzll(hi));
  return lo ? 64 - std::size_t(__builtin_clzll(lo)) : 0;
}
}  // namespace

std::size_t InlineRational::bits() const {
  if (big_) return std::max(mpz_sizeinbase(big_->get_num_mpz_t(), 2), mpz_sizeinbase(big_->get_den_mpz_t(), 2));
  // The denominator is >= 1, so the maximum is >= 1 (mpz_sizeinbase(0) is 1).
  return std::max(width128(u128(n_ < 0 ? -n_ : n_)), width128(u128(d_)));
}

std::size_t InlineRational::numerator_bits() const {
  if (big_) return sgn(*big_) == 0 ? 0 : mpz_sizeinbase(big_->get_num_mpz_t(), 2);
  return width128(u128(n_ < 0 ? -n_ : n_));
}

std::size_t InlineRational::denominator_bits() const {
  if (big_) return mpz_sizeinbase(big_->get_den_mpz_t(), 2);
  return width128(u128(d_));
}

std::size_t InlineRational::denominator_limbs() const {
  if (big_) return mpz_size(big_->get_den_mpz_t());
  return (u128(d_) >> 64) ? 2 : 1;
}

double InlineRational::nearest() const {
  if (!big_) {
    const double a = double(n_), b = double(d_);
    if (i128(a) == n_ && i128(b) == d_) return a / b;  // one correctly rounded operation
    if ((d_ & (d_ - 1)) == 0) {
      // A dyadic n / 2^k whose numerator has more than 53 significant bits
      // (the float optimisation's subdivided nets, optimize/element_nets.cpp):
      // round |n| to 53 bits, ties to even, then scale by 2^(shift - k). The
      // scaling is exact: |n| < 2^126 and k <= 126, so the result's exponent
      // stays within [-125, 126], far inside the normal range (no second
      // rounding as a subnormal would take).
      const u128 m = n_ < 0 ? u128(-n_) : u128(n_);
      const int shift = int(width128(m)) - 53;  // > 0: n_ is not a double
      u128 q = m >> shift;
      const u128 rest = m & ((u128(1) << shift) - 1), half = u128(1) << (shift - 1);
      if (rest > half || (rest == half && (q & 1))) ++q;  // q <= 2^53: exact as a double
      const double r = std::ldexp(double(static_cast<std::uint64_t>(q)), shift - ctz128(u128(d_)));
      return n_ < 0 ? -r : r;
    }
  }
  return nearest_double(rational());
}

std::pair<double, double> truncation_interval(const Rational& q) {
  const double d = q.get_d();
  if (!std::isfinite(d) || std::fabs(d) > 1e300) return CGAL::to_interval(q);
  const int s = sgn(q);
  if (s == 0) return {0.0, 0.0};
  return s > 0 ? std::make_pair(d, std::nextafter(d, HUGE_VAL)) : std::make_pair(std::nextafter(d, -HUGE_VAL), d);
}

std::pair<double, double> InlineRational::interval() const {
  if (big_) return truncation_interval(*big_);
  if (n_ == 0) return {0.0, 0.0};
  const double a = double(n_), b = double(d_);
  const double q = a / b;
  if (i128(a) == n_ && i128(b) == d_) {
    // a and b exact: q is the rounded quotient (to nearest, or directed
    // when a filter has set the FPU rounding), within an ulp of the value,
    // and exact iff the remainder a - q b (exact by FMA) is zero.
    if (std::fma(-q, b, a) == 0) return {q, q};
    return widen(q, 1);
  }
  // a and b each within an ulp, the quotient within another (the filters
  // call this with the FPU rounding upward, CGAL::Protect_FPU_rounding, so
  // every rounding counts as directed): a relative error below 3.01 2^-52,
  // less than 7 ulps of q (|q| >= 2^-126 is normal).
  return widen(q, 8);
}

int InlineRational::compare(const InlineRational& a, const InlineRational& b) {
  if (!a.big_ && !b.big_) {
    if (a.d_ == b.d_) return a.n_ < b.n_ ? -1 : (a.n_ > b.n_ ? 1 : 0);
    const int sa = a.sign(), sb = b.sign();
    if (sa != sb) return sa < sb ? -1 : 1;
    i128 l, r;
    if (!__builtin_mul_overflow(a.n_, b.d_, &l) && !__builtin_mul_overflow(b.n_, a.d_, &r))
      return l < r ? -1 : (l > r ? 1 : 0);
  }
  const int c = mpq_cmp(a.mpq(scratch.a), b.mpq(scratch.b));
  return c < 0 ? -1 : (c > 0 ? 1 : 0);
}

mpq_srcptr InlineRational::mpq(mpq_ptr tmp) const {
  if (big_) return big_->get_mpq_t();
  set_mpz(mpq_numref(tmp), n_);
  set_mpz(mpq_denref(tmp), d_);
  return tmp;
}

InlineRational InlineRational::from_mpq(mpq_srcptr q) {
  InlineRational r;
  i128 n, d;
  if (get_i128(mpq_numref(q), n) && get_i128(mpq_denref(q), d)) {
    r.n_ = n;
    r.d_ = d;
  } else {
    r.big_ = new Rational(q);
  }
  return r;
}

InlineRational InlineRational::slow(const InlineRational& a, const InlineRational& b, char op) {
  mpq_srcptr x = a.mpq(scratch.a), y = b.mpq(scratch.b);
  switch (op) {
    case '+': mpq_add(scratch.r, x, y); break;
    case '-': mpq_sub(scratch.r, x, y); break;
    case '*': mpq_mul(scratch.r, x, y); break;
    default: mpq_div(scratch.r, x, y); break;
  }
  return from_mpq(scratch.r);
}

namespace {
/// floor(q) of an inline value, as an inline integer.
i128 floor_of(i128 n, i128 d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }
}  // namespace

InlineRational InlineRational::reduced(i128 num, i128 den) {
  InlineRational r;
  if (num == 0) return r;
  const i128 g = i128(gcd(u128(iabs(num)), u128(den)));
  r.n_ = div_exact(num, g);
  r.d_ = div_exact(den, g);
  return r;
}

InlineRational InlineRational::small_combination(const InlineRational* const* q, const unsigned long* c, int k,
                                                 unsigned long m) {
  // Short operands (numerators and denominators below 2^60, weights and m
  // below 16; the common case after the short choices): every product is
  // below 2^124 and the sum of three below 2^126, so no overflow checks.
  if (k <= 3 && m < 16) {
    constexpr i128 lim = i128(1) << 60;
    bool short_ok = true;
    i128 l = 1;
    for (int t = 0; short_ok && t < k; ++t) {
      const InlineRational& v = *q[t];
      short_ok = !v.big_ && c[t] < 16 && v.n_ < lim && v.n_ > -lim && v.d_ < lim;
      if (short_ok && v.d_ != l && v.d_ != 1) {
        l = div_exact(l, i128(gcd(u128(l), u128(v.d_)))) * v.d_;  // < 2^120
        short_ok = l < lim;
      }
    }
    if (short_ok) {
      i128 num = 0;
      for (int t = 0; t < k; ++t) num += q[t]->n_ * div_exact(l, q[t]->d_) * i128(c[t]);
      return reduced(num, l * i128(m));
    }
  }
  // Inline: the sum over the least common denominator L, then one reduction
  // of N / (m L). Any overflow (or a GMP operand) takes the operator chain.
  bool inline_ok = m < (1ul << 62);
  i128 lcm = 1;
  for (int t = 0; inline_ok && t < k; ++t) {
    if (q[t]->big_ || c[t] >= (1ul << 62)) {
      inline_ok = false;
      break;
    }
    const i128 d = q[t]->d_;
    if (d == lcm || d == 1) continue;
    const i128 g = i128(gcd(u128(lcm), u128(d)));
    inline_ok = mul_fits(div_exact(lcm, g), d, lcm);
  }
  i128 num = 0;
  for (int t = 0; inline_ok && t < k; ++t) {
    i128 a, b;
    inline_ok = mul_fits(q[t]->n_, div_exact(lcm, q[t]->d_), a) && mul_fits(a, i128(c[t]), b) && fits(num + b);
    if (inline_ok) num += b;
  }
  i128 den;
  if (inline_ok && mul_fits(lcm, i128(m), den)) return reduced(num, den);
  InlineRational sum = 0;
  for (int t = 0; t < k; ++t) sum = sum + InlineRational(c[t]) * *q[t];
  return sum / InlineRational(m);
}

InlineRational InlineRational::simplest_between(const InlineRational& lo, const InlineRational& hi) {
  // The continued-fraction recursion of core/rational.cpp's
  // simplest_between() (the same, unique result), in inline numbers while
  // they stay inline.
  if (lo.big_ || hi.big_) return InlineRational(bguard::simplest_between(lo.rational(), hi.rational()));
  if (lo.n_ < 0 && hi.n_ > 0) return InlineRational(0);
  if (hi.n_ <= 0) return -simplest_between(-hi, -lo);
  // 0 <= lo < hi.
  const i128 fl = floor_of(lo.n_, lo.d_);
  InlineRational next;
  next.n_ = fl + 1;
  if (next < hi) return next;  // an integer strictly inside
  InlineRational f;
  f.n_ = fl;
  const InlineRational a = lo - f, b = hi - f;
  if (a.sign() == 0) {  // y > 1/b: the smallest integer above 1/b
    const InlineRational inv = InlineRational(1) / b;
    if (inv.big_) return InlineRational(bguard::simplest_between(lo.rational(), hi.rational()));
    InlineRational y;
    y.n_ = floor_of(inv.n_, inv.d_) + 1;
    return f + InlineRational(1) / y;
  }
  const InlineRational ib = InlineRational(1) / b, ia = InlineRational(1) / a;
  return f + InlineRational(1) / simplest_between(ib, ia);
}

}  // namespace bguard
