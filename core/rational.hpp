// Exact rational numbers and lossless number (de)serialisation.
//
// bguard's data model is exact: every input number is either a JSON number,
// taken as the exact double it denotes, or a string "p/q" / "p" of decimal
// integers (an exact rational). Output numbers are written so that reading them
// back yields the identical value (doubles with round-trip precision, rationals
// as "p/q" strings).
#pragma once

#include <gmpxx.h>

#include <optional>
#include <string>
#include <string_view>

namespace bguard {

using Rational = mpq_class;

/// Parses "p/q" or "p" (optional sign, decimal digits, q != 0) into a canonical
/// rational. Returns std::nullopt for anything else (no whitespace, no decimals).
std::optional<Rational> parse_rational_string(std::string_view text);

/// The exact rational value of a finite double. Precondition: std::isfinite(v).
Rational rational_from_double(double v);

/// True iff q is exactly representable as a double (then *out receives it).
bool exact_double(const Rational& q, double* out = nullptr);

/// Whether q is num / 2^k with |num| < 2^53 and k <= 1022: zero or a normal
/// double, decided from the numbers' sizes without converting (a few
/// instructions, where a conversion and the way back cost thousands). Every
/// such q is a double; the converse fails only for subnormals and integers
/// of more than 53 bits (exact_double decides those).
inline bool short_dyadic(const Rational& q) {
  const mpz_srcptr num = q.get_num_mpz_t(), den = q.get_den_mpz_t();
  if (mpz_sizeinbase(num, 2) > 53) return false;
  const mp_bitcnt_t k = mpz_scan1(den, 0);  // den > 0 (canonical)
  return mpz_sizeinbase(den, 2) == k + 1 && k <= 1022;
}

/// The double nearest to q, ties to even (IEEE 754 round-to-nearest of the
/// exact value, subnormals included; +-inf beyond the double range). A
/// construction rounded this way is off by at most half an ulp, however deep
/// the exact construction was. Exact doubles come back unchanged; `exact`
/// (optional) tells whether q was one.
double nearest_double(const Rational& q, bool* exact = nullptr);
/// The nearest double of num / den (den != 0), ties to even, without
/// reducing the fraction first (no gcd).
double nearest_double(const mpz_class& num, const mpz_class& den);

/// Shortest decimal text that reads back as exactly v (std::to_chars).
std::string double_to_string(double v);

/// "p/q" (or "p" for integers), canonical.
std::string rational_to_string(const Rational& q);

/// Nearest double (rounding toward zero as mpq_get_d does). Lossy: for display
/// and for floating-point filters only.
inline double to_double(const Rational& q) { return q.get_d(); }
inline double to_double(double v) { return v; }

}  // namespace bguard

namespace bguard {
/// Parses a decimal number as written ("0.01", "1e-2", "-3.5E+4", "7") or a
/// rational "p/q" into its exact value (0.01 is 1/100, not the double 0.01).
std::optional<Rational> parse_decimal(std::string_view text);
}  // namespace bguard

namespace bguard {
/// The rational with the smallest denominator (then smallest |numerator|)
/// strictly between lo and hi (Stern-Brocot / continued fractions).
/// Precondition: lo < hi.
Rational simplest_between(const Rational& lo, const Rational& hi);

/// The binomial coefficient C(n, k), 0 <= k <= n.
Rational binomial(int n, int k);
}  // namespace bguard
