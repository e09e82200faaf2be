// JSON <-> exact number helpers shared by every reader and writer.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "core/rational.hpp"

namespace bguard {

/// The exact value of a JSON number (integer or double) or of a "p/q" string.
/// Returns std::nullopt with `why` set for anything else (NaN, Inf, objects, ...).
std::optional<Rational> json_to_rational(const nlohmann::json& v, std::string* why);

/// Appends a number to `out`: as a JSON double when `as_double` and the value
/// is exactly a double, otherwise as a "p/q" string. Never loses precision.
void append_number(std::string& out, const Rational& q, bool as_double);
void append_number(std::string& out, double v);

}  // namespace bguard
