// `bguard bench run`: runs every (instance, variant) of the selected shard
// in an isolated worker process and appends one row per run (issue 5, item 1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/tasks.hpp"

namespace bguard::harness {

struct DriverOptions {
  std::vector<std::string> datasets;  ///< dataset folders
  std::vector<ConstructionId> constructions{ConstructionId::automatic};
  std::vector<std::string> backends{"exact", "float"};
  std::vector<OPoint> o_points{OPoint::midpoint};
  std::vector<std::string> mus{"1e-2"};  ///< the variants: make_variants(constructions, backends, o_points, mus)
  int jobs = 1;                        ///< concurrent workers (>= 1)
  double timeout_s = 600;              ///< wall-clock limit per run (> 0); the worker is SIGKILLed after it
  std::uint64_t memory_bytes = 0;      ///< RLIMIT_AS per worker; 0 = no limit
  std::string out;                     ///< results directory (created)
  Shard shard;
  int save_meshes = 1;                 ///< keep the meshes of the first K instances of each dataset
  bool progress = true;                ///< progress lines on stderr
  std::string exe;                     ///< the bguard binary that runs `bench worker`
  Step3Option step3;                   ///< --step3 SPEC: step (3) of every variant (part of the keys)
  std::string optimize;                ///< --optimize SPEC: the stage after step (5) in every run (empty: none)
};

/// Parses "4G", "512M", "100K", "123B" (powers of 1024) or a plain number of
/// MiB; "0" means no limit. nullopt for anything else.
std::optional<std::uint64_t> parse_memory(const std::string& text);

/// Runs the pending tasks (those whose key is not yet in runs.jsonl) and
/// returns 0 when every task of the shard has a row (failure rows included),
/// 5 (I/O) if the results could not be written, 2 for bad datasets, 130 if
/// interrupted by SIGINT/SIGTERM. `context` is the header of this invocation.
int run_driver(const DriverOptions& opt, const nlohmann::ordered_json& context);

/// Builds the final row of a finished worker from its output and wait status
/// (exposed for tests). `timed_out`: the driver killed it at the deadline.
nlohmann::ordered_json classify_worker(const Task& t, const std::string& out, const std::string& err, int wait_status,
                                       bool timed_out, const DriverOptions& opt);

}  // namespace bguard::harness
