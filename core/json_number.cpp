#include "core/json_number.hpp"

#include <cmath>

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

void append_number(std::string& out, const Rational& q, bool as_double) {
  double d;
  if (as_double && exact_double(q, &d)) {
    out += double_to_string(d);
    return;
  }
  out += '"';
  out += rational_to_string(q);
  out += '"';
}

void append_number(std::string& out, double v) { out += double_to_string(v); }

}  // namespace bguard
