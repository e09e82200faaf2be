#include "verify/verify_mesh.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "verify/conformance.hpp"
#include "verify/continuity.hpp"

namespace bguard::verify {

const char* to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::passed: return "passed";
    case CheckStatus::failed: return "failed";
    case CheckStatus::undecided: return "undecided";
    case CheckStatus::not_applicable: return "not_applicable";
  }
  return "?";
}

void CheckResult::add(std::string code, std::string message, std::int64_t triangle, CheckStatus s) {
  ++finding_count;
  if (findings.size() < kMaxStoredFindings) findings.push_back(Finding{std::move(code), std::move(message), triangle});
  if (s == CheckStatus::failed) status = CheckStatus::failed;
  else if (status != CheckStatus::failed) status = CheckStatus::undecided;
}

bool CheckResult::has(const std::string& code) const {
  for (const auto& f : findings)
    if (f.code == code) return true;
  return false;
}

bool VerifyReport::certified() const {
  if (checks.empty()) return false;
  for (const auto& c : checks)
    if (!c.passed()) return false;
  return undecided == 0 && irregular == 0;
}

const CheckResult* VerifyReport::check(const std::string& name) const {
  for (const auto& c : checks)
    if (c.name == name) return &c;
  return nullptr;
}

bool VerifyReport::has(const std::string& name, const std::string& code) const {
  const CheckResult* c = check(name);
  return c && c->has(code);
}

namespace {

/// A rational for a message: exact when short, else its double ("~x").
std::string short_rational(const Rational& q) {
  std::string s = rational_to_string(q);
  if (s.size() <= 40) return s;
  char buf[40];
  std::snprintf(buf, sizeof buf, "~%.17g", q.get_d());
  return buf;
}

nlohmann::json num(double v) {
  if (std::isfinite(v)) return v;
  return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
}

}  // namespace

std::string VerifyReport::summary() const {
  std::string s = certified() ? "CERTIFIED" : "NOT CERTIFIED";
  if (conformance == ConformanceMode::rounded) s += " (rounded conformance: curve edges are the nearest doubles of the input curve)";
  s += ": " + std::to_string(elements.size()) + " elements\n";
  for (const auto& c : checks) {
    s += "  " + c.name + ": " + to_string(c.status);
    if (c.finding_count) s += " (" + std::to_string(c.finding_count) + " findings)";
    s += "\n";
    for (std::size_t i = 0; i < c.findings.size() && i < 5; ++i)
      s += "    [" + c.findings[i].code + "] " + c.findings[i].message + "\n";
    if (c.finding_count > 5) s += "    ... " + std::to_string(c.finding_count - 5) + " more\n";
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "  elements: %zu regular, %zu irregular, %zu undecided; min det J lower bound %.6g\n"
                "  det J filter: %zu calls, %zu decided by the double filter, %zu by the fixed-point stage, "
                "%zu exact fallbacks, %zu subdivisions\n",
                regular, irregular, undecided, min_lower_bound, jacobian.filter_calls, jacobian.filter_certified,
                jacobian.fixed_point_certified, jacobian.exact_fallbacks, jacobian.subdivisions);
  s += buf;
  if (quality_computed) {
    std::snprintf(buf, sizeof buf, "  degenerate in double: %zu elements\n", degenerate_in_double);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "  time: %.3f s\n", seconds);
  s += buf;
  return s;
}

std::string VerifyReport::to_json() const {
  using nlohmann::json;
  json j;
  j["format"] = "bguard-verify-report";
  j["version"] = 1;
  j["certified"] = certified();
  j["conformance_mode"] = to_string(conformance);
  j["seconds"] = seconds;
  json cs = json::array();
  for (const auto& c : checks) {
    json jc{{"name", c.name}, {"status", to_string(c.status)}, {"finding_count", c.finding_count}, {"note", c.note}};
    json fs = json::array();
    for (const auto& f : c.findings) fs.push_back({{"code", f.code}, {"message", f.message}, {"triangle", f.triangle}});
    jc["findings"] = fs;
    cs.push_back(jc);
  }
  j["checks"] = cs;
  j["counts"] = {{"elements", elements.size()}, {"certified_regular", regular}, {"certified_irregular", irregular},
                 {"undecided", undecided}};
  j["det_jacobian"] = {{"filter_calls", jacobian.filter_calls},
                       {"filter_certified", jacobian.filter_certified},
                       {"fixed_point_certified", jacobian.fixed_point_certified},
                       {"exact_fallbacks", jacobian.exact_fallbacks},
                       {"subdivisions", jacobian.subdivisions},
                       {"min_lower_bound", num(min_lower_bound)}};
  json pa{{"boundary_loops", partition.boundary_loops}, {"interior_vertices", partition.interior_vertices}};
  if (partition.area_available) {
    pa["element_area_sum"] = rational_to_string(partition.element_area_sum);
    pa["domain_area"] = rational_to_string(partition.domain_area);
  }
  j["partition"] = pa;
  if (quality_computed) j["degenerate_in_double"] = degenerate_in_double;
  json es = json::array();
  for (const auto& e : elements) {
    json je{{"status", to_string(e.status)},
            {"lower_bound", num(e.lower_bound)},
            {"subdivisions", e.subdivisions},
            {"exact", e.exact}};
    if (e.has_witness)
      je["witness"] = {{"barycentric", {rational_to_string(e.witness[0]), rational_to_string(e.witness[1]),
                                        rational_to_string(e.witness[2])}},
                       {"value", rational_to_string(e.witness_value)},
                       {"value_double", num(e.witness_value.get_d())}};
    if (quality_computed) {
      je["min_scaled_jacobian"] = num(e.quality.min_scaled_jacobian);
      je["max_conformal_distortion"] = num(e.quality.max_conformal_distortion);
      je["regular_in_double"] = e.quality.regular_in_double;
    }
    es.push_back(je);
  }
  j["elements"] = es;
  return j.dump(1) + "\n";
}

namespace {

CheckResult check_regularity(const Mesh<Rational>& mesh, const VerifyOptions& opt, VerifyReport& rep) {
  CheckResult reg;
  reg.name = "regularity";
  reg.note = "det J Bernstein coefficients (interval filter, exact fallback, exact subdivision up to " +
             std::to_string(opt.jacobian.max_subdivisions) + " bisections per element)";
  rep.elements.resize(mesh.triangles.size());
  rep.min_lower_bound = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const ElementBound b = jacobian_bound(mesh, t, opt.jacobian, &rep.jacobian);
    ElementReport& e = rep.elements[t];
    e.status = b.status;
    e.lower_bound = b.lower_bound;
    e.subdivisions = b.subdivisions;
    e.exact = b.exact;
    e.has_witness = b.has_witness;
    if (b.has_witness) {
      e.witness = b.witness;
      e.witness_value = b.witness_value;
    }
    rep.min_lower_bound = std::min(rep.min_lower_bound, b.lower_bound);
    const std::string tri = "triangle " + std::to_string(t);
    if (b.nonpositive_weight) {
      reg.add("nonpositive_weight", tri + " has a weight <= 0", std::int64_t(t));
      ++rep.irregular;
    } else if (b.status == ElementStatus::certified_irregular) {
      std::string where = "det J <= 0 at a point";
      if (b.has_witness)
        where = "det J = " + short_rational(b.witness_value) + " <= 0 at barycentric (" + short_rational(b.witness[0]) +
                ", " + short_rational(b.witness[1]) + ", " + short_rational(b.witness[2]) + ")";
      reg.add("irregular_element", tri + " is certified irregular (" + where + "; lower bound " +
                                       std::to_string(b.lower_bound) + ")",
              std::int64_t(t));
      ++rep.irregular;
    } else if (b.status == ElementStatus::undecided) {
      reg.add("undecided_element", tri + " is undecided after " + std::to_string(b.subdivisions) + " subdivisions",
              std::int64_t(t), CheckStatus::undecided);
      ++rep.undecided;
    } else {
      ++rep.regular;
    }
  }
  if (mesh.triangles.empty()) {
    reg.add("empty_mesh", "the mesh has no triangles");
    rep.min_lower_bound = 0;
  }
  return reg;
}

void add_quality(const Mesh<Rational>& mesh, const VerifyOptions& opt, VerifyReport& rep) {
  if (!opt.quality) return;
  rep.quality_computed = true;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    rep.elements[t].quality = element_quality(mesh, t, rep.elements[t].status, opt.jacobian);
    if (!rep.elements[t].quality.regular_in_double) ++rep.degenerate_in_double;
  }
}

}  // namespace

VerifyReport verify_regularity(const Mesh<Rational>& mesh, const VerifyOptions& opt, const std::string& reason) {
  const auto start = std::chrono::steady_clock::now();
  VerifyReport rep;
  rep.checks.push_back(check_regularity(mesh, opt, rep));
  rep.checks.push_back(check_continuity(mesh));
  for (const char* name : {"conformance", "partition"}) {
    CheckResult c;
    c.name = name;
    c.status = CheckStatus::not_applicable;
    c.note = reason;
    rep.checks.push_back(std::move(c));
  }
  add_quality(mesh, opt, rep);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

VerifyReport verify_mesh(const Mesh<Rational>& mesh, const CurveSet& curves, const VerifyOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  VerifyReport rep;
  rep.checks.push_back(check_regularity(mesh, opt, rep));
  rep.conformance = opt.conformance;
  rep.checks.push_back(check_conformance(mesh, curves, opt.conformance, &rep.conforms_exactly));
  rep.checks.push_back(check_continuity(mesh));
  CheckResult part = check_partition(mesh, curves, &rep.partition, opt.conformance);
  const DomainMode want = opt.domain != DomainMode::auto_detect ? opt.domain : curves.domain;
  if (want != DomainMode::auto_detect && want != mesh.domain)
    part.add("domain_mode", std::string(opt.domain != DomainMode::auto_detect ? "--domain requests" : "the curves request") +
                                " domain mode " + to_string(want) + " but the mesh is in mode " + to_string(mesh.domain) +
                                (opt.domain == DomainMode::auto_detect ? " (verify with the --domain the mesh was made with)" : ""));
  rep.checks.push_back(std::move(part));
  add_quality(mesh, opt, rep);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace bguard::verify
