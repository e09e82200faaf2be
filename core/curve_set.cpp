#include "core/curve_set.hpp"

#include <algorithm>

namespace bguard {

const char* to_string(CurveRole r) {
  switch (r) {
    case CurveRole::boundary: return "boundary";
    case CurveRole::interface: return "interface";
    case CurveRole::feature: return "feature";
  }
  return "?";
}

const char* to_string(DomainMode m) {
  switch (m) {
    case DomainMode::auto_detect: return "auto";
    case DomainMode::closed: return "closed";
    case DomainMode::bbox: return "bbox";
  }
  return "?";
}

std::optional<DomainMode> parse_domain_mode(std::string_view text) {
  for (const DomainMode m : {DomainMode::auto_detect, DomainMode::closed, DomainMode::bbox})
    if (text == to_string(m)) return m;
  return std::nullopt;
}

bool InputCurve::is_polynomial() const {
  if (weights.empty()) return true;
  return std::all_of(weights.begin(), weights.end(), [&](const Rational& w) { return w == weights.front(); });
}

std::size_t CurveSet::max_degree() const {
  std::size_t d = 0;
  for (const auto& c : curves) d = std::max(d, c.degree());
  return d;
}

}  // namespace bguard
