// The stats record of one pipeline run (docs/formats.md, "bguard-stats v1"):
// per-step milliseconds, counts, predicate filter figures and the outcome.
// The harness writes one such record per run as a JSON line.
#pragma once

#include <string>

#include "backends/pipeline_types.hpp"

namespace bguard {

std::string mesh_stats_json(bool ok, Step failed_step, const std::string& reason, DomainMode domain,
                            const PipelineStats& s, const std::string& backend, const std::string& mu,
                            const std::string& input, double ms_read, double ms_write);

}  // namespace bguard
