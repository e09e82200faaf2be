#include "backends/stats_json.hpp"

#include <nlohmann/json.hpp>

namespace bguard {

// The fixed keys of the "ms" and "counts" objects stay as in bguard-stats v1
// (reports and old result files read them); every stage also appears, with
// all its counters, in the "stages" list.
nlohmann::ordered_json stats_ms_json(const PipelineStats& s, double ms_read, double ms_write) {
  nlohmann::ordered_json j;
  j["read"] = ms_read;
  for (const char* k : {"input_checks", "step1", "step2", "step3", "step4", "step5"}) j[k] = s.ms(k);
  for (const auto& st : s.stages)
    if (!j.contains(st.key)) j[st.key] = st.ms;  // later stages (e.g. optimisation)
  j["pipeline"] = s.ms_total;
  j["write"] = ms_write;
  return j;
}

nlohmann::ordered_json stats_counts_json(const PipelineStats& s) {
  return {{"input_curves", s.input_curves},
          {"bisections_step1", s.count("step1", "bisections")},
          {"bisections_step2", s.count("step2", "bisections")},
          {"pieces_after_step1", s.count("step1", "pieces")},
          {"pieces", s.pieces},
          {"max_depth", s.max_depth},
          {"envelope_tests", s.count("step2", "envelope_tests")},
          {"envelope_exact_tests", s.count("step2", "envelope_exact_tests")},
          {"curved_elements", s.curved_elements},
          {"straight_elements", s.straight_elements},
          {"elements", s.curved_elements + s.straight_elements},
          {"split_triangles", s.count("step3", "split_triangles")},
          {"vertices", s.vertices},
          {"degree", s.degree}};
}

nlohmann::ordered_json stats_numbers_json(const PipelineStats& s) {
  const auto& n = s.numbers;
  return {{"count", n.count},
          {"numerator_bits_total", n.numerator_bits_total},
          {"numerator_bits_max", n.numerator_bits_max},
          {"denominator_bits_total", n.denominator_bits_total},
          {"denominator_bits_max", n.denominator_bits_max}};
}

nlohmann::ordered_json stats_predicates_json(const PipelineStats& s) {
  return {{"invocations", s.predicates.invocations}, {"exact_fallbacks", s.predicates.exact_fallbacks}};
}

nlohmann::ordered_json stats_stages_json(const PipelineStats& s) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& st : s.stages) {
    nlohmann::ordered_json c = nlohmann::ordered_json::object();
    for (const auto& [k, v] : st.counts) c[k] = v;
    a.push_back({{"key", st.key},
                 {"name", st.name},
                 {"ms", st.ms},
                 {"counts", c},
                 {"predicates", {{"invocations", st.predicates.invocations},
                                 {"exact_fallbacks", st.predicates.exact_fallbacks}}}});
  }
  return a;
}

std::string mesh_stats_json(bool ok, Step failed_step, const std::string& reason, DomainMode domain,
                            const PipelineStats& s, const Variant& variant, ConstructionId used,
                            const std::string& input, double ms_read, double ms_write) {
  nlohmann::ordered_json j;
  j["format"] = "bguard-stats";
  j["version"] = 1;
  j["input"] = input;
  j["variant"] = Variant{used, variant.backend, variant.mu, variant.o_point, variant.step3}.name();
  j["construction"] = to_string(variant.construction);
  j["construction_used"] = to_string(used);
  j["backend"] = variant.backend;
  j["o_point"] = to_string(variant.o_point);
  j["step3"] = variant.step3.text();
  j["mu"] = variant.mu;
  j["outcome"] = ok ? "success" : "failure";
  if (!ok) {
    j["failed_step"] = step_name(failed_step);
    j["failed_step_number"] = int(failed_step);
    j["reason"] = reason;
  }
  j["domain"] = to_string(domain);
  j["ms"] = stats_ms_json(s, ms_read, ms_write);
  j["counts"] = stats_counts_json(s);
  j["predicates"] = stats_predicates_json(s);
  j["numbers"] = stats_numbers_json(s);
  j["stages"] = stats_stages_json(s);
  return j.dump(1) + "\n";
}

}  // namespace bguard
