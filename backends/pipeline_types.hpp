// Options, statistics and the outcome of one run of the pipeline.
#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "backends/predicate_stats.hpp"
#include "backends/variant.hpp"
#include "core/curve_set.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// Whether steps (4) and (5) check the Prop. 3.9 premise on every net they
/// build. automatic: in inexact backends only, where rounding can break it;
/// the exact backend's nets satisfy it by the proof of Sec. 3.6 (and tests
/// certify them with the independent verifier).
enum class SelfCheck { automatic, always, never };

struct PipelineOptions {
  ConstructionId construction = ConstructionId::automatic;  ///< element construction (backends/variant.hpp)
  OPoint o_point = OPoint::midpoint;       ///< RBG: the point o of Def. 5 (Fig. 7)
  Rational mu = Rational(1, 100);          ///< guard offset parameter (Sec. 3.2; default 1e-2, Sec. 5.6)
  DomainMode domain = DomainMode::auto_detect;  ///< overrides the file's mode unless auto
  bool check_input = true;                 ///< run the exact Sec. 3.1 checks first
  SelfCheck self_check = SelfCheck::automatic;
  /// Exact backend: free choices (BG guards, split points, the bbox
  /// rectangle) as short dyadic points inside their regions
  /// (backends/short_choices.hpp, issue 10); false: the paper's formulas.
  /// The float backend always uses the formulas (its doubles are short).
  bool short_choices = true;
  /// Step (3): the plain constrained Delaunay triangulation (default) or
  /// its Delaunay refinement with an angle and size criterion (Variant::step3).
  Step3Option step3;
  int max_depth = 1100;                    ///< depth of a piece below its input curve (a 1e-300 rad corner needs ~1000)
  std::size_t max_pieces = 4'000'000;      ///< total curve pieces, bounds memory
  std::size_t max_memory = 0;              ///< resident bytes (core/memory_budget.hpp); 0 = the default
};

/// Which step failed. 0 means the input (format or Sec. 3.1 assumptions).
enum class Step : int { input = 0, bisect_until_guardable = 1, resolve_envelope_conflicts = 2,
                        triangulate = 3, curved_elements = 4, straight_elements = 5,
                        optimize = 6 };  ///< the optional stage after (5), optimize/pipeline_stage.hpp
const char* step_name(Step s);

/// One named stage of the pipeline (libigl/PMP style: a pipeline is a list
/// of stages, each with its own figures). Keys: "input_checks", "step1" ...
/// "step5" (later stages, e.g. optimisation, append themselves).
struct StageStats {
  std::string key;    ///< short key used in JSON "ms" and rows: "step1"
  std::string name;   ///< step_name(): "step1_bisect_until_guardable"
  double ms = 0;
  /// Named counters in insertion order. A deque: a reference from count()
  /// stays valid when later counters are added.
  std::deque<std::pair<std::string, std::size_t>> counts;
  PredicateStats predicates;  ///< predicate calls made during this stage

  std::size_t& count(std::string_view counter);  ///< creates the counter at 0
  std::size_t get(std::string_view counter) const;  ///< 0 when absent
};

struct PipelineStats {
  std::vector<StageStats> stages;  ///< in execution order
  double ms_total = 0;
  // Whole-run figures (not owned by a stage).
  std::size_t input_curves = 0, pieces = 0, vertices = 0;
  std::size_t curved_elements = 0, straight_elements = 0;
  int max_depth = 0;
  int degree = 0;       ///< mesh order (rational meshes: input degree + 1, docs/design.md)
  PredicateStats predicates;  ///< all stages
  /// The sizes of the numbers the mesh writes (control point coordinates
  /// and weights, as the exact rationals they are; a double is a dyadic
  /// rational): how many, and the total and largest bit lengths of their
  /// numerators and denominators (issue "short rationals": the cost of every
  /// later operation on the mesh, the verifier's included).
  struct NumberSizes {
    std::size_t count = 0;
    std::size_t numerator_bits_total = 0, numerator_bits_max = 0;
    std::size_t denominator_bits_total = 0, denominator_bits_max = 0;
  } numbers;

  StageStats& stage(std::string_view key);        ///< creates it (with name) if absent
  const StageStats* find(std::string_view key) const;
  double ms(std::string_view key) const;          ///< 0 when absent
  /// A counter of a stage; 0 when absent.
  std::size_t count(std::string_view key, std::string_view counter) const;
};

/// The name of a stage key ("step1" -> "step1_bisect_until_guardable").
std::string stage_name(std::string_view key);

template <class FT>
struct PipelineResult {
  bool ok = false;
  Step failed_step = Step::input;
  std::string reason;          ///< one line: what failed, naming curves where it can
  DomainMode domain = DomainMode::bbox;  ///< the mode actually used
  ConstructionId construction = ConstructionId::bg;  ///< the construction used (auto resolved)
  Mesh<FT> mesh;
  PipelineStats stats;
};

}  // namespace bguard
