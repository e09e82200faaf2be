#include "backends/variant.hpp"

namespace bguard {

namespace {
/// A registry entry: a value and its name (one table per enumeration).
template <class T>
struct Named {
  T id;
  const char* name;
};
constexpr Named<ConstructionId> kConstructions[] = {{ConstructionId::bg, "bg"},
                                                    {ConstructionId::rbg, "rbg"},
                                                    {ConstructionId::rbg_conepair, "rbg-conepair"},
                                                    {ConstructionId::rbg_visibility, "rbg-visibility"}};
constexpr Named<OPoint> kOPoints[] = {{OPoint::midpoint, "midpoint"},
                                      {OPoint::p0, "p0"},
                                      {OPoint::below_w, "below-w"},
                                      {OPoint::below_half_w, "below-half-w"}};

template <class T, std::size_t N>
const char* name_of(const Named<T> (&table)[N], T id) {
  for (const auto& e : table)
    if (e.id == id) return e.name;
  return "?";
}
template <class T, std::size_t N>
std::optional<T> parse_name(const Named<T> (&table)[N], std::string_view text) {
  for (const auto& e : table)
    if (text == e.name) return e.id;
  return std::nullopt;
}
template <class T, std::size_t N>
std::string list_names(const Named<T> (&table)[N]) {
  std::string s;
  for (const auto& e : table) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}
}  // namespace

const char* to_string(ConstructionId c) {
  return c == ConstructionId::automatic ? "auto" : name_of(kConstructions, c);
}
const char* to_string(OPoint o) { return name_of(kOPoints, o); }

std::optional<ConstructionId> parse_construction(std::string_view text) {
  if (text == "auto") return ConstructionId::automatic;
  return parse_name(kConstructions, text);
}
std::optional<OPoint> parse_o_point(std::string_view text) { return parse_name(kOPoints, text); }

const std::vector<std::string>& construction_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& e : kConstructions) v.emplace_back(e.name);
    return v;
  }();
  return names;
}

std::string construction_list() { return list_names(kConstructions); }
std::string o_point_list() { return list_names(kOPoints); }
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
