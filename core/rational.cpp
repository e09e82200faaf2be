#include "core/rational.hpp"

#include <charconv>
#include <cmath>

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
  const double d = q.get_d();
  if (!std::isfinite(d)) return false;
  if (rational_from_double(d) != q) return false;
  if (out) *out = d;
  return true;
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
