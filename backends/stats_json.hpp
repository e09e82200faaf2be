// The stats record of one pipeline run (docs/formats.md, "bguard-stats v1"):
// per-step milliseconds, counts, predicate filter figures and the outcome.
// The harness writes one such record per run as a JSON line.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "backends/pipeline_types.hpp"

namespace bguard {

/// The "ms" object: per-phase milliseconds (read and write as measured by the caller).
nlohmann::ordered_json stats_ms_json(const PipelineStats& s, double ms_read, double ms_write);
/// The "counts" object: bisections, pieces, elements, envelope tests, ...
nlohmann::ordered_json stats_counts_json(const PipelineStats& s);
/// The "predicates" object: filtered predicate invocations and exact fallbacks.
nlohmann::ordered_json stats_predicates_json(const PipelineStats& s);

/// The "numbers" object: PipelineStats::NumberSizes.
nlohmann::ordered_json stats_numbers_json(const PipelineStats& s);

/// The "stages" list: per named stage its key, name, ms, counters and predicate figures.
nlohmann::ordered_json stats_stages_json(const PipelineStats& s);

/// The whole bguard-stats record of `bguard mesh --stats`. `used` is the
/// construction the run resolved `variant.construction` to.
std::string mesh_stats_json(bool ok, Step failed_step, const std::string& reason, DomainMode domain,
                            const PipelineStats& s, const Variant& variant, ConstructionId used,
                            const std::string& input, double ms_read, double ms_write);

}  // namespace bguard
