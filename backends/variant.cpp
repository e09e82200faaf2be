#include "backends/variant.hpp"

#include <cstdlib>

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
double Step3Option::angle_degrees() const { return std::strtod(angle.c_str(), nullptr); }
Rational Step3Option::size_value() const { return parse_decimal(size).value_or(Rational(0)); }
std::string Step3Option::text() const { return refine ? "cdt:" + angle + "," + size : "plain"; }

std::optional<Step3Option> parse_step3(std::string_view text, std::string* why) {
  auto bad = [why](std::string w) -> std::optional<Step3Option> {
    if (why) *why = std::move(w);
    return std::nullopt;
  };
  Step3Option o;
  if (text == "plain") return o;
  if (text.substr(0, 3) != "cdt" || (text.size() > 3 && text[3] != ':'))
    return bad("step 3 must be plain or cdt[:ANGLE[,SIZE]], got '" + std::string(text) + "'");
  o.refine = true;
  if (text.size() <= 4) return o;
  std::string_view rest = text.substr(4);
  const auto comma = rest.find(',');
  const std::string angle(rest.substr(0, comma));
  if (comma != std::string_view::npos) o.size = std::string(rest.substr(comma + 1));
  // The angle: a plain decimal in (0, 30]. Above 30 deg Delaunay refinement
  // need not terminate (Chew, Shewchuk); Ruppert's guarantee is 20.7 deg.
  char* end = nullptr;
  const double a = std::strtod(angle.c_str(), &end);
  if (angle.empty() || end != angle.c_str() + angle.size() || !(a > 0) || !(a <= 30))
    return bad("the step 3 angle must be a number of degrees in (0, 30], got '" + angle + "'");
  o.angle = angle;
  const auto size = parse_decimal(o.size);
  if (o.size.empty() || !size || *size < 0)
    return bad("the step 3 size must be a number >= 0 (0: no size criterion), got '" + o.size + "'");
  return o;
}

std::string Variant::name() const {
  std::string s = std::string(to_string(construction)) + "/" + backend;
  if (o_point != OPoint::midpoint) s += std::string("+o=") + to_string(o_point);
  if (step3.refine) s += "+step3=" + step3.text();
  return s;
}

std::optional<Variant> parse_variant_name(std::string_view text) {
  Variant v;
  std::string_view rest = text;
  if (const auto plus = rest.find('+'); plus != std::string_view::npos) {
    std::string_view opts = rest.substr(plus + 1);
    rest = rest.substr(0, plus);
    while (!opts.empty()) {
      const auto next = opts.find('+');
      const std::string_view opt = opts.substr(0, next);
      opts = next == std::string_view::npos ? std::string_view() : opts.substr(next + 1);
      if (opt.substr(0, 2) == "o=") {
        const auto o = parse_o_point(opt.substr(2));
        if (!o) return std::nullopt;
        v.o_point = *o;
      } else if (opt.substr(0, 6) == "step3=") {
        const auto s3 = parse_step3(opt.substr(6));
        if (!s3 || !s3->refine) return std::nullopt;
        v.step3 = *s3;
      } else {
        return std::nullopt;
      }
    }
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
