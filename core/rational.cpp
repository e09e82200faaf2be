#include "core/rational.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace bguard {

namespace {
bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}
}  // namespace

std::optional<Rational> parse_rational_string(std::string_view text) {
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body[0] == '-' || body[0] == '+')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  const auto slash = body.find('/');
  const std::string_view num = body.substr(0, slash);
  const std::string_view den = slash == std::string_view::npos ? std::string_view("1") : body.substr(slash + 1);
  if (!all_digits(num) || !all_digits(den)) return std::nullopt;
  mpz_class n(std::string(num), 10), d(std::string(den), 10);
  if (d == 0) return std::nullopt;
  Rational q(n, d);
  q.canonicalize();
  if (negative) q = -q;
  return q;
}

Rational rational_from_double(double v) {
  Rational q;
  mpq_set_d(q.get_mpq_t(), v);  // exact: every finite double is a dyadic rational
  return q;
}

bool exact_double(const Rational& q, double* out) {
  if (short_dyadic(q)) {  // num / 2^k, |num| < 2^53: both conversions exact, no division
    if (out) *out = std::ldexp(mpz_get_d(q.get_num_mpz_t()), -int(mpz_scan1(q.get_den_mpz_t(), 0)));
    return true;
  }
  const double d = q.get_d();
  if (!std::isfinite(d)) return false;
  if (rational_from_double(d) != q) return false;
  if (out) *out = d;
  return true;
}

double nearest_double(const Rational& q, bool* exact) {
  if (exact) *exact = true;
  const int s = sgn(q);
  if (s == 0) return 0.0;
  {  // fast path: q is a double (mpq_get_d truncates, so it is then exact)
    double d;
    if (exact_double(q, &d)) return d;
  }
  if (exact) *exact = false;
  return nearest_double(q.get_num(), q.get_den());
}

double nearest_double(const mpz_class& num, const mpz_class& den) {
  const int s = sgn(num) * sgn(den);
  if (s == 0) return 0.0;
  // Scratch numbers kept per thread: the float backend rounds every
  // rational piece's unit-end-weight fractions through here, and fresh
  // temporaries (copies, shifts) were a tenth of rbg/float's instructions on
  // rational D in allocation and reallocation (issue 9).
  thread_local mpz_class a, b, sn, sd, m, r;
  mpz_abs(a.get_mpz_t(), num.get_mpz_t());
  mpz_abs(b.get_mpz_t(), den.get_mpz_t());
  // E = floor(log2(a / b)): 2^E <= a/b < 2^(E+1).
  long e = long(mpz_sizeinbase(a.get_mpz_t(), 2)) - long(mpz_sizeinbase(b.get_mpz_t(), 2));
  {
    int c;
    if (e >= 0) {
      mpz_mul_2exp(sd.get_mpz_t(), b.get_mpz_t(), mp_bitcnt_t(e));
      c = mpz_cmp(a.get_mpz_t(), sd.get_mpz_t());
    } else {
      mpz_mul_2exp(sn.get_mpz_t(), a.get_mpz_t(), mp_bitcnt_t(-e));
      c = mpz_cmp(sn.get_mpz_t(), b.get_mpz_t());
    }
    if (c < 0) --e;
  }
  if (e > 1023) return s * std::numeric_limits<double>::infinity();
  // Scale so that the integer part is the 53-bit significand (normal range)
  // or the multiple of 2^-1074 (subnormal range), then round the remainder.
  const long k = e >= -1022 ? 52 - e : 1074;
  if (k >= 0) {
    mpz_mul_2exp(sn.get_mpz_t(), a.get_mpz_t(), mp_bitcnt_t(k));
    mpz_set(sd.get_mpz_t(), b.get_mpz_t());
  } else {
    mpz_set(sn.get_mpz_t(), a.get_mpz_t());
    mpz_mul_2exp(sd.get_mpz_t(), b.get_mpz_t(), mp_bitcnt_t(-k));
  }
  mpz_fdiv_qr(m.get_mpz_t(), r.get_mpz_t(), sn.get_mpz_t(), sd.get_mpz_t());
  mpz_mul_2exp(r.get_mpz_t(), r.get_mpz_t(), 1);
  const int c = mpz_cmp(r.get_mpz_t(), sd.get_mpz_t());
  if (c > 0 || (c == 0 && mpz_odd_p(m.get_mpz_t()))) mpz_add_ui(m.get_mpz_t(), m.get_mpz_t(), 1);
  // m <= 2^53 is a double; the scaling is exact (or overflows to inf when
  // rounding carried 2^1024 - 2^970 and more up to 2^1024).
  return s * std::ldexp(mpz_get_d(m.get_mpz_t()), int(-k));
}

std::string double_to_string(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // Keep it a JSON number that reads back as a double, e.g. "1" stays "1".
  return s;
}

std::string rational_to_string(const Rational& q) { return q.get_str(10); }

}  // namespace bguard

namespace bguard {
std::optional<Rational> parse_decimal(std::string_view text) {
  if (auto q = parse_rational_string(text)) return q;
  std::string_view s = text;
  bool negative = false;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  const auto epos = s.find_first_of("eE");
  std::string_view mant = s.substr(0, epos);
  long exp10 = 0;
  if (epos != std::string_view::npos) {
    std::string_view e = s.substr(epos + 1);
    bool eneg = false;
    if (!e.empty() && (e[0] == '-' || e[0] == '+')) {
      eneg = e[0] == '-';
      e.remove_prefix(1);
    }
    if (e.empty() || e.size() > 6) return std::nullopt;
    for (char c : e) {
      if (c < '0' || c > '9') return std::nullopt;
      exp10 = exp10 * 10 + (c - '0');
    }
    if (eneg) exp10 = -exp10;
  }
  const auto dot = mant.find('.');
  std::string digits(mant.substr(0, dot));
  if (dot != std::string_view::npos) {
    const std::string_view frac = mant.substr(dot + 1);
    digits += frac;
    exp10 -= long(frac.size());
  }
  if (digits.empty()) return std::nullopt;
  for (char c : digits)
    if (c < '0' || c > '9') return std::nullopt;
  mpz_class num(digits, 10), pow10;
  mpz_ui_pow_ui(pow10.get_mpz_t(), 10, unsigned(exp10 < 0 ? -exp10 : exp10));
  Rational q = exp10 < 0 ? Rational(num, pow10) : Rational(num * pow10);
  q.canonicalize();
  return negative ? Rational(-q) : q;
}
}  // namespace bguard

namespace bguard {
Rational simplest_between(const Rational& lo, const Rational& hi) {
  if (lo < 0 && hi > 0) return Rational(0);
  if (hi <= 0) return Rational(-simplest_between(Rational(-hi), Rational(-lo)));
  // 0 <= lo < hi. The continued fraction of the answer, term by term, on
  // numerators and denominators (integers, nothing reduced): with fl =
  // floor(lo), either the integer fl + 1 lies strictly inside, or x =
  // fl + 1/y with y strictly between 1/(hi - fl) and 1/(lo - fl) (y the
  // smallest integer above 1/(hi - fl) when lo = fl). The convergents'
  // recurrence gives the answer reduced (convergents are coprime). The same
  // recursion on mpq numbers reduced every intermediate fraction: a tenth of
  // rbg/exact's instructions on rational D (issue 9).
  mpz_class ln = lo.get_num(), ld = lo.get_den(), hn = hi.get_num(), hd = hi.get_den();
  mpz_class h1 = 1, h2 = 0, k1 = 0, k2 = 1, fl, t;  // convergents h/k: (h1, k1) the latest
  auto push = [&](const mpz_class& a) {
    t = a * h1 + h2, h2 = h1, h1 = t;
    t = a * k1 + k2, k2 = k1, k1 = t;
  };
  for (;;) {
    mpz_fdiv_q(fl.get_mpz_t(), ln.get_mpz_t(), ld.get_mpz_t());
    mpz_class next = fl + 1;
    if (next * hd < hn) {  // fl + 1 < hi
      push(next);
      break;
    }
    push(fl);
    mpz_class a = ln - fl * ld, b = hn - fl * hd;  // lo - fl = a / ld, hi - fl = b / hd
    if (sgn(a) == 0) {
      mpz_fdiv_q(t.get_mpz_t(), hd.get_mpz_t(), b.get_mpz_t());  // floor(1 / (hi - fl))
      push(mpz_class(t + 1));
      break;
    }
    // Next: lo' = 1 / (hi - fl) = hd / b, hi' = 1 / (lo - fl) = ld / a.
    ln = std::move(hd);
    hn = std::move(ld);
    ld = std::move(b);
    hd = std::move(a);
  }
  return Rational(h1, k1);
}
Rational binomial(int n, int k) {
  mpz_class r;
  mpz_bin_uiui(r.get_mpz_t(), static_cast<unsigned long>(n), static_cast<unsigned long>(k));
  return Rational(r);
}

}  // namespace bguard
