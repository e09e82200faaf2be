// Options, statistics and the outcome of one run of the pipeline.
#pragma once

#include <cstddef>
#include <string>

#include "backends/predicate_stats.hpp"
#include "core/curve_set.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// Whether steps (4) and (5) check the Prop. 3.9 premise on every net they
/// build. automatic: in inexact backends only, where rounding can break it;
/// the exact backend's nets satisfy it by the proof of Sec. 3.6 (and tests
/// certify them with the independent verifier).
enum class SelfCheck { automatic, always, never };

struct PipelineOptions {
  Rational mu = Rational(1, 100);          ///< guard offset parameter (Sec. 3.2; default 1e-2, Sec. 5.6)
  DomainMode domain = DomainMode::auto_detect;  ///< overrides the file's mode unless auto
  bool check_input = true;                 ///< run the exact Sec. 3.1 checks first
  SelfCheck self_check = SelfCheck::automatic;
  int max_depth = 1100;                    ///< depth of a piece below its input curve (a 1e-300 rad corner needs ~1000)
  std::size_t max_pieces = 4'000'000;      ///< total curve pieces, bounds memory
  std::size_t max_memory = 0;              ///< resident bytes (core/memory_budget.hpp); 0 = the default
};

/// Which step failed. 0 means the input (format or Sec. 3.1 assumptions).
enum class Step : int { input = 0, bisect_until_guardable = 1, resolve_envelope_conflicts = 2,
                        triangulate = 3, curved_elements = 4, straight_elements = 5 };
const char* step_name(Step s);

struct PipelineStats {
  double ms_input_checks = 0, ms_step1 = 0, ms_step2 = 0, ms_step3 = 0, ms_step4 = 0, ms_step5 = 0, ms_total = 0;
  std::size_t input_curves = 0;
  std::size_t bisections_step1 = 0, bisections_step2 = 0;
  std::size_t pieces_after_step1 = 0, pieces = 0;
  std::size_t envelope_tests = 0, envelope_exact_tests = 0;  ///< candidate pairs; those the interval filter left to the exact test
  std::size_t curved_elements = 0, straight_elements = 0, split_triangles = 0;
  std::size_t vertices = 0;
  int max_depth = 0;
  PredicateStats predicates;
};

template <class FT>
struct PipelineResult {
  bool ok = false;
  Step failed_step = Step::input;
  std::string reason;          ///< one line: what failed, naming curves where it can
  DomainMode domain = DomainMode::bbox;  ///< the mode actually used
  Mesh<FT> mesh;
  PipelineStats stats;
};

}  // namespace bguard
