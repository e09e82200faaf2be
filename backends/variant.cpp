#include "backends/variant.hpp"

namespace bguard {

namespace {
struct ConstructionEntry {
  ConstructionId id;
  const char* name;
};
constexpr ConstructionEntry kConstructions[] = {{ConstructionId::bg, "bg"},
                                                {ConstructionId::rbg, "rbg"},
                                                {ConstructionId::rbg_conepair, "rbg-conepair"},
                                                {ConstructionId::rbg_visibility, "rbg-visibility"}};
struct OPointEntry {
  OPoint id;
  const char* name;
};
constexpr OPointEntry kOPoints[] = {{OPoint::midpoint, "midpoint"},
                                    {OPoint::p0, "p0"},
                                    {OPoint::below_w, "below-w"},
                                    {OPoint::below_half_w, "below-half-w"}};
}  // namespace

const char* to_string(ConstructionId c) {
  if (c == ConstructionId::automatic) return "auto";
  for (const auto& e : kConstructions)
    if (e.id == c) return e.name;
  return "?";
}

const char* to_string(OPoint o) {
  for (const auto& e : kOPoints)
    if (e.id == o) return e.name;
  return "?";
}

std::optional<ConstructionId> parse_construction(std::string_view text) {
  if (text == "auto") return ConstructionId::automatic;
  for (const auto& e : kConstructions)
    if (text == e.name) return e.id;
  return std::nullopt;
}

std::optional<OPoint> parse_o_point(std::string_view text) {
  for (const auto& e : kOPoints)
    if (text == e.name) return e.id;
  return std::nullopt;
}

const std::vector<std::string>& construction_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& e : kConstructions) v.emplace_back(e.name);
    return v;
  }();
  return names;
}

std::string construction_list() {
  std::string s;
  for (const auto& n : construction_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string Variant::name() const {
  std::string s = std::string(to_string(construction)) + "/" + backend;
  if (o_point != OPoint::midpoint) s += std::string("+o=") + to_string(o_point);
  return s;
}

std::optional<Variant> parse_variant_name(std::string_view text) {
  Variant v;
  std::string_view rest = text;
  if (const auto plus = rest.find('+'); plus != std::string_view::npos) {
    std::string_view opt = rest.substr(plus + 1);
    rest = rest.substr(0, plus);
    if (opt.substr(0, 2) != "o=") return std::nullopt;
    const auto o = parse_o_point(opt.substr(2));
    if (!o) return std::nullopt;
    v.o_point = *o;
  }
  if (const auto slash = rest.find('/'); slash != std::string_view::npos) {
    const auto c = parse_construction(rest.substr(0, slash));
    if (!c) return std::nullopt;
    v.construction = *c;
    rest = rest.substr(slash + 1);
  }
  if (rest.empty()) return std::nullopt;
  v.backend = std::string(rest);
  return v;
}

}  // namespace bguard
