// One run, in the worker process: read the instance, mesh it with one variant
// (construction, backend, o-point, mu; backends/variant.hpp, backends/pipeline.hpp),
// verify the output exactly (verify/), and describe it as one bguard-run v2 row
// (harness/README.md).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backends/variant.hpp"
#include "core/mesh.hpp"

namespace bguard::harness {

/// The row format written by this harness (harness/README.md).
inline constexpr int kRowVersion = 2;

struct WorkerRequest {
  std::string dataset, instance, file;
  Variant variant;  ///< construction, backend, o-point and mu of the run
  std::string mesh_out;  ///< if set and meshing succeeds: write the mesh here and per-element quality to mesh_out + ".quality.json"
  std::string optimize;  ///< if set: the optimisation stage after step (5) with this spec (optimize/pipeline_stage.hpp)
};

/// Exit code of a worker that ran out of memory (std::bad_alloc under the
/// driver's RLIMIT_AS); the driver turns it into an "oom" failure row.
inline constexpr int kWorkerOutOfMemory = 86;

/// Test-only fault injection. Honoured only when the environment variable
/// BGUARD_TEST_FAULT_INJECTION=1 is set AND the instance name starts with
/// "fault_segv" (raise SIGSEGV), "fault_hang" (sleep forever), "fault_oom"
/// (allocate until the memory limit) or "fault_abort" (std::abort). The fault
/// tests in tests/harness use it; a normal run never sets the variable.
void maybe_inject_fault(const std::string& instance);

/// The row of one run. Never throws for bad data: unreadable or invalid input,
/// failed steps, failed verification and internal errors are failure rows.
/// std::bad_alloc propagates (the caller exits with kWorkerOutOfMemory).
nlohmann::ordered_json run_one(const WorkerRequest& req);

/// A failure row for a run whose worker produced no row (crash, timeout, oom).
/// Its "construction_used" is null (the run did not get far enough to tell).
nlohmann::ordered_json failure_row(const std::string& dataset, const std::string& instance, const std::string& file,
                                   const Variant& variant, const std::string& kind, const std::string& reason);

/// Height over width of every curved element (mesh.curved[t] == 1), in triangle
/// order: with base edge a->b the triangle edge on the curve (the curve edge of
/// t, edge 0 if the mesh lists none for it) and c the opposite corner,
/// distance(c, line ab) / |ab|, in doubles (statistics, not a certificate).
std::vector<double> curved_height_over_width(const Mesh<Rational>& mesh);

/// {"max", "mean", "count"} of curved_height_over_width (max and mean null when
/// there is no curved element): the row's "element_height_over_width".
nlohmann::ordered_json height_over_width_summary(const std::vector<double>& hw);

/// Fig. 21's logarithmic histogram layout: bins of log10(scaled Jacobian) from
/// kHistLo to 0, kHistPerDecade bins per decade; values <= 0 and below 10^kHistLo
/// are counted separately.
inline constexpr int kHistLo = -16;
inline constexpr int kHistPerDecade = 4;

}  // namespace bguard::harness
