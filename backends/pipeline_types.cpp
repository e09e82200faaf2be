#include "backends/pipeline_types.hpp"

namespace bguard {

std::size_t& StageStats::count(std::string_view counter) {
  for (auto& [k, v] : counts)
    if (k == counter) return v;
  counts.emplace_back(std::string(counter), 0);
  return counts.back().second;
}

std::size_t StageStats::get(std::string_view counter) const {
  for (const auto& [k, v] : counts)
    if (k == counter) return v;
  return 0;
}

std::string stage_name(std::string_view key) {
  if (key == "input_checks") return step_name(Step::input);
  if (key == "step1") return step_name(Step::bisect_until_guardable);
  if (key == "step2") return step_name(Step::resolve_envelope_conflicts);
  if (key == "step3") return step_name(Step::triangulate);
  if (key == "step4") return step_name(Step::curved_elements);
  if (key == "step5") return step_name(Step::straight_elements);
  if (key == "optimize") return step_name(Step::optimize);
  return std::string(key);
}

StageStats& PipelineStats::stage(std::string_view key) {
  for (auto& s : stages)
    if (s.key == key) return s;
  StageStats s;
  s.key = std::string(key);
  s.name = stage_name(key);
  stages.push_back(std::move(s));
  return stages.back();
}

const StageStats* PipelineStats::find(std::string_view key) const {
  for (const auto& s : stages)
    if (s.key == key) return &s;
  return nullptr;
}

double PipelineStats::ms(std::string_view key) const {
  const StageStats* s = find(key);
  return s ? s->ms : 0.0;
}

std::size_t PipelineStats::count(std::string_view key, std::string_view counter) const {
  const StageStats* s = find(key);
  return s ? s->get(counter) : 0;
}

}  // namespace bguard
