#include "core/curve_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/file_io.hpp"
#include "core/json_number.hpp"
#include "core/svg_import.hpp"

namespace bguard {

using nlohmann::json;

namespace {

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(long curve, const std::string& id, const std::string& reason) const {
    throw InputError(source, curve, id, reason);
  }

  Rational number(const json& v, long curve, const std::string& id, const std::string& what) const {
    std::string why;
    auto q = json_to_rational(v, &why);
    if (!q) fail(curve, id, what + ": " + why);
    return *q;
  }

  Rational coordinate(const json& v, long curve, const std::string& id, const std::string& what) const {
    Rational q = number(v, curve, id, what);
    // Compared exactly; both the doubles 1e-100 / 1e100 and the exact powers
    // of ten are inside.
    static const Rational hi = std::max(rational_from_double(kMaxCoordinate), *parse_decimal("1e100"));
    static const Rational lo = std::min(rational_from_double(kMinNonzeroCoordinate), *parse_decimal("1e-100"));
    if (q != 0) {
      const Rational mag = abs(q);
      if (mag > hi || mag < lo)
        fail(curve, id, what + " = " + magnitude_text(q) +
                            " is outside the admissible coordinate range (0 or 1e-100 <= |x| <= 1e100)");
    }
    return q;
  }

  /// A short decimal approximation of q, also beyond the double range.
  static std::string magnitude_text(const Rational& q) {
    const double d = q.get_d();
    char buf[64];
    if (std::isfinite(d) && d != 0) {
      std::snprintf(buf, sizeof buf, "%.6g", d);
      return buf;
    }
    // log10 |q| from the digit counts (within one).
    const long e = long(mpz_sizeinbase(q.get_num_mpz_t(), 10)) - long(mpz_sizeinbase(q.get_den_mpz_t(), 10));
    std::snprintf(buf, sizeof buf, "%sabout 1e%ld", sgn(q) < 0 ? "-" : "", e);
    return buf;
  }

  Vec2<Rational> point(const json& v, long curve, const std::string& id, const std::string& what) const {
    if (!v.is_array() || v.size() != 2) fail(curve, id, what + ": expected [x, y]");
    return {coordinate(v[0], curve, id, what + ".x"), coordinate(v[1], curve, id, what + ".y")};
  }

  std::vector<Vec2<Rational>> poles(const json& v, long curve, const std::string& id) const {
    if (!v.is_array()) fail(curve, id, "\"poles\" must be an array of [x, y]");
    std::vector<Vec2<Rational>> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(point(v[i], curve, id, "pole " + std::to_string(i)));
    if (out.size() < 2)
      fail(curve, id, "degree " + std::string(out.empty() ? "undefined (no poles)" : "0 (a single pole)") +
                          ": a curve needs at least 2 poles");
    return out;
  }

  std::vector<Rational> weights(const json& v, long curve, const std::string& id, std::size_t count) const {
    if (!v.is_array()) fail(curve, id, "\"weights\" must be an array of numbers");
    if (v.size() != count)
      fail(curve, id, "has " + std::to_string(v.size()) + " weights for " + std::to_string(count) + " poles");
    std::vector<Rational> w;
    for (std::size_t i = 0; i < v.size(); ++i) {
      Rational q = number(v[i], curve, id, "weight " + std::to_string(i));
      if (q <= 0) fail(curve, id, "weight " + std::to_string(i) + " = " + rational_to_string(q) + " is not positive");
      w.push_back(q);
    }
    return w;
  }

  void interval(const json& v, InputCurve& c, long curve) const {
    if (!v.is_array() || v.size() != 2) fail(curve, c.id, "parameter interval must be [t0, t1]");
    c.t_start = number(v[0], curve, c.id, "t0");
    c.t_end = number(v[1], curve, c.id, "t1");
    if (!(c.t_start >= 0 && c.t_start < c.t_end && c.t_end <= 1))
      fail(curve, c.id, "parameter interval [" + rational_to_string(c.t_start) + ", " + rational_to_string(c.t_end) +
                            "] must satisfy 0 <= t0 < t1 <= 1");
  }

  std::string id_of(const json& obj, const char* key, long curve) const {
    if (!obj.contains(key)) return std::to_string(curve);
    const json& v = obj[key];
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    fail(curve, "", std::string("\"") + key + "\" must be a string or an integer");
  }

  // --- the authors' / TriWild form ----------------------------------------
  InputCurve authors_curve(const json& obj, long k) const {
    if (!obj.is_object()) fail(k, "", "expected an object with \"type\" and \"poles\"");
    InputCurve c;
    c.id = id_of(obj, "curve_id", k);
    c.role = CurveRole::boundary;
    const std::string type = obj.contains("type") && obj["type"].is_string() ? obj["type"].get<std::string>() : "";
    if (type == "Line") {
      if (obj.contains("poles")) c.poles = poles(obj["poles"], k, c.id);
      else {
        if (!obj.contains("start") || !obj.contains("end")) fail(k, c.id, "Line needs \"start\" and \"end\"");
        c.poles = {point(obj["start"], k, c.id, "start"), point(obj["end"], k, c.id, "end")};
      }
      if (c.poles.size() != 2) fail(k, c.id, "Line must have exactly 2 poles");
    } else if (type == "BezierCurve" || type == "RationalBezier") {
      if (!obj.contains("poles")) fail(k, c.id, "missing \"poles\"");
      c.poles = poles(obj["poles"], k, c.id);
      const char* wkey = obj.contains("weights") ? "weights" : (obj.contains("weigths") ? "weigths" : nullptr);
      if (wkey) c.weights = weights(obj[wkey], k, c.id, c.poles.size());
    } else {
      fail(k, c.id, "unknown \"type\" " + (type.empty() ? std::string("(missing)") : "\"" + type + "\"") +
                        "; expected BezierCurve, RationalBezier or Line");
    }
    if (obj.contains("paras")) interval(obj["paras"], c, k);
    return c;
  }

  // --- bguard-curves v1 ---------------------------------------------------
  InputCurve bguard_curve(const json& obj, long k) const {
    if (!obj.is_object()) fail(k, "", "expected an object with \"poles\"");
    InputCurve c;
    c.id = id_of(obj, "id", k);
    const std::string role = obj.contains("role") && obj["role"].is_string() ? obj["role"].get<std::string>() : "boundary";
    if (role == "boundary") c.role = CurveRole::boundary;
    else if (role == "interface") c.role = CurveRole::interface;
    else if (role == "feature") c.role = CurveRole::feature;
    else fail(k, c.id, "unknown role \"" + role + "\"; expected boundary, interface or feature");
    if (!obj.contains("poles")) fail(k, c.id, "missing \"poles\"");
    c.poles = poles(obj["poles"], k, c.id);
    if (obj.contains("weights")) c.weights = weights(obj["weights"], k, c.id, c.poles.size());
    if (obj.contains("interval")) interval(obj["interval"], c, k);
    return c;
  }
};

}  // namespace

CurveSet parse_curves(const std::string& text, const std::string& source) {
  Reader r{source};
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(source, -1, "", std::string("malformed JSON: ") + e.what());
  }
  CurveSet set;
  set.source = source;
  if (doc.is_array()) {
    set.format = "authors";
    for (std::size_t k = 0; k < doc.size(); ++k) set.curves.push_back(r.authors_curve(doc[k], long(k)));
  } else if (doc.is_object() && doc.value("format", "") == "bguard-curves") {
    set.format = "bguard-curves";
    if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() != 1)
      throw InputError(source, -1, "", "unsupported bguard-curves version (this build reads version 1)");
    const std::string dom = doc.value("domain", "auto");
    const auto mode = parse_domain_mode(dom);
    if (!mode) throw InputError(source, -1, "", "unknown domain \"" + dom + "\"; expected auto, closed or bbox");
    set.domain = *mode;
    if (!doc.contains("curves") || !doc["curves"].is_array())
      throw InputError(source, -1, "", "missing \"curves\" array");
    const json& cs = doc["curves"];
    for (std::size_t k = 0; k < cs.size(); ++k) set.curves.push_back(r.bguard_curve(cs[k], long(k)));
  } else {
    throw InputError(source, -1, "",
                     std::string("expected a JSON array of curves (authors' form) or an object with "
                                 "\"format\": \"bguard-curves\", got ") + doc.type_name());
  }
  if (set.curves.empty()) throw InputError(source, -1, "", "no curves");
  return set;
}

CurveSet read_curves(const std::string& path) {
  // SVG wherever curves are read: its filled region (bguard import svg with
  // the defaults), refused when anything of the drawing would be left out.
  if (has_svg_extension(path)) {
    ImportResult r = import_svg(path, SvgOptions{}, /*run_input_checks=*/false);
    if (r.notes.has_warnings())
      throw InputError(path, -1, "", "SVG with features bguard does not read (" + r.notes.lines().front() +
                                         "): import it with `bguard import svg`, which reports and leaves them out");
    return std::move(r.set);
  }
  const std::string text = read_file(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path, -1, "", "empty file");
  return parse_curves(text, path);
}

std::string curves_to_json(const CurveSet& set) {
  std::string out = "{\"format\": \"bguard-curves\", \"version\": 1, \"domain\": \"";
  out += to_string(set.domain);
  out += "\", \"curves\": [\n";
  for (std::size_t k = 0; k < set.curves.size(); ++k) {
    const InputCurve& c = set.curves[k];
    out += "  {\"id\": " + json(c.id).dump() + ", \"role\": \"" + to_string(c.role) + "\", \"poles\": [";
    for (std::size_t i = 0; i < c.poles.size(); ++i) {
      if (i) out += ", ";
      out += '[';
      append_number(out, c.poles[i].x, true);
      out += ", ";
      append_number(out, c.poles[i].y, true);
      out += ']';
    }
    out += ']';
    if (!c.weights.empty()) {
      out += ", \"weights\": [";
      for (std::size_t i = 0; i < c.weights.size(); ++i) {
        if (i) out += ", ";
        append_number(out, c.weights[i], true);
      }
      out += ']';
    }
    if (c.t_start != 0 || c.t_end != 1) {
      out += ", \"interval\": [";
      append_number(out, c.t_start, true);
      out += ", ";
      append_number(out, c.t_end, true);
      out += ']';
    }
    out += k + 1 < set.curves.size() ? "},\n" : "}\n";
  }
  out += "]}\n";
  return out;
}

}  // namespace bguard
