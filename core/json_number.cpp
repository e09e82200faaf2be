#include "core/json_number.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace bguard {

std::optional<Rational> json_to_rational(const nlohmann::json& v, std::string* why) {
  if (v.is_number_integer()) {
    if (v.is_number_unsigned()) return Rational(mpz_class(std::to_string(v.get<std::uint64_t>()), 10));
    return Rational(mpz_class(std::to_string(v.get<std::int64_t>()), 10));
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
      if (why) *why = "number is not finite";
      return std::nullopt;
    }
    return rational_from_double(d);
  }
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    if (auto q = parse_rational_string(s)) return q;
    if (why) *why = "string \"" + s + "\" is not an exact rational \"p/q\" or \"p\" of decimal integers";
    return std::nullopt;
  }
  if (why) *why = std::string("expected a number, got ") + v.type_name();
  return std::nullopt;
}

namespace {
/// Appends "p/q" (or "p") straight from GMP into `out`, without temporaries.
void append_rational_text(std::string& out, const Rational& q) {
  mpz_srcptr num = q.get_num_mpz_t(), den = q.get_den_mpz_t();
  const bool integer = mpz_cmp_ui(den, 1) == 0;
  const std::size_t need = mpz_sizeinbase(num, 10) + (integer ? 0 : mpz_sizeinbase(den, 10)) + 3;
  const std::size_t old = out.size();
  out.resize(old + need);
  char* p = out.data() + old;
  mpz_get_str(p, 10, num);
  p += std::strlen(p);
  if (!integer) {
    *p++ = '/';
    mpz_get_str(p, 10, den);
    p += std::strlen(p);
  }
  out.resize(std::size_t(p - out.data()));
}
}  // namespace

void append_number(std::string& out, const Rational& q, bool as_double) {
  double d;
  if (as_double && exact_double(q, &d)) {
    out += double_to_string(d);
    return;
  }
  out += '"';
  append_rational_text(out, q);
  out += '"';
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

}  // namespace bguard
