#include "backends/stats_json.hpp"

#include <nlohmann/json.hpp>

namespace bguard {

nlohmann::ordered_json stats_ms_json(const PipelineStats& s, double ms_read, double ms_write) {
  return {{"read", ms_read},     {"input_checks", s.ms_input_checks}, {"step1", s.ms_step1},
          {"step2", s.ms_step2}, {"step3", s.ms_step3},               {"step4", s.ms_step4},
          {"step5", s.ms_step5}, {"pipeline", s.ms_total},            {"write", ms_write}};
}

nlohmann::ordered_json stats_counts_json(const PipelineStats& s) {
  return {{"input_curves", s.input_curves},
          {"bisections_step1", s.bisections_step1},
          {"bisections_step2", s.bisections_step2},
          {"pieces_after_step1", s.pieces_after_step1},
          {"pieces", s.pieces},
          {"max_depth", s.max_depth},
          {"envelope_tests", s.envelope_tests},
          {"envelope_exact_tests", s.envelope_exact_tests},
          {"curved_elements", s.curved_elements},
          {"straight_elements", s.straight_elements},
          {"elements", s.curved_elements + s.straight_elements},
          {"split_triangles", s.split_triangles},
          {"vertices", s.vertices}};
}

nlohmann::ordered_json stats_predicates_json(const PipelineStats& s) {
  return {{"invocations", s.predicates.invocations}, {"exact_fallbacks", s.predicates.exact_fallbacks}};
}

std::string mesh_stats_json(bool ok, Step failed_step, const std::string& reason, DomainMode domain,
                            const PipelineStats& s, const std::string& backend, const std::string& mu,
                            const std::string& input, double ms_read, double ms_write) {
  nlohmann::ordered_json j;
  j["format"] = "bguard-stats";
  j["version"] = 1;
  j["input"] = input;
  j["backend"] = backend;
  j["mu"] = mu;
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
  return j.dump(1) + "\n";
}

}  // namespace bguard
