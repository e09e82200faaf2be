// Dataset generators (issue 4): the random sets A, B, C, D of BG 2020 Sec. 5.2,
// their rational variants (RBG 2022 Sec. 5), size sweeps for BG Table 3, and
// the papers' figures as named instances.
//
// Every instance is *proven* to satisfy the input assumptions of BG Sec. 3.1
// by core/input_checks.hpp (the same exact checks the mesher uses); candidates
// that fail are rejected and resampled, and the rejections are counted.
//
// Determinism: an instance depends only on (dataset, parameters, seed, index,
// kGeneratorVersion; the seed mixes kSeedEpoch). Randomness comes from gen::Rng (xoshiro256**), and
// coordinates are integers on a lattice (or exact rationals) computed from
// integer arithmetic and IEEE basic operations only (see detmath.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/input_checks.hpp"
#include "core/rational.hpp"

namespace bguard::gen {

/// Bumped whenever any generator's output for a given seed changes (written
/// to every manifest). History: 2 = D with more than 2,000 pieces draws
/// curves shortened by sqrt(2000 / N) (random_sets.cpp); all else as in 1.
inline constexpr int kGeneratorVersion = 2;
/// Mixed into every instance seed. Kept at 1 when a version changes only some
/// generators, so that the others keep their instances.
inline constexpr int kSeedEpoch = 1;

enum class DatasetKind { random, sweep, named };

struct DatasetInfo {
  std::string name;         ///< command-line name, e.g. "A", "fig16", "sweep-1000"
  DatasetKind kind;
  std::string description;  ///< one line, for `bguard gen --list`
  std::size_t default_curves = 0;  ///< random / sweep: target curve count
  int default_degree = 3;
  std::string paper;               ///< where it comes from, e.g. "BG Sec. 5.2"
};

/// Every dataset and named figure, in listing order.
const std::vector<DatasetInfo>& all_datasets();
/// nullptr when unknown. Names are case-sensitive except A-D (a-d accepted).
const DatasetInfo* find_dataset(const std::string& name);

struct GenParams {
  std::string dataset;
  std::size_t count = 0;      ///< instances; 0 = the dataset's default (1000 random, 1 sweep-10000, all named)
  std::uint64_t seed = 1;
  int degree = 0;             ///< 0 = default (3)
  std::size_t curves = 0;     ///< 0 = the dataset's default
  bool rational = false;      ///< random weights in (0.1, 10) on inner control points (RBG Sec. 5)
  Rational size = 1;          ///< side length of the domain square / rectangle width (> 0)
};

/// One generated instance, proven.
struct Instance {
  std::string name;           ///< file stem, e.g. "A_0007"
  CurveSet set;
  std::size_t rejections = 0; ///< candidate proofs that failed before acceptance
  InputCheckStats proof;      ///< statistics of the accepting proof
};

/// Resolves defaults and checks the parameters; returns an empty string when
/// valid, else a message naming the bad parameter (a usage error).
std::string validate(GenParams& p);

/// Number of instances a (validated) parameter set produces.
std::size_t instance_count(const GenParams& p);

/// Generates instance `index` (0-based, < instance_count(p)) of a validated
/// parameter set. Deterministic. Throws std::runtime_error only when the
/// rejection budget runs out (a generator bug, not an input problem).
Instance generate_instance(const GenParams& p, std::size_t index);

/// The exact Sec. 3.1 proof used for every instance (check_input_assumptions
/// with the default budgets). Returns true iff no violation.
bool prove(const CurveSet& set, InputCheckResult* result = nullptr);

struct WriteSummary {
  std::size_t instances = 0, curves = 0, rejections = 0;
  double seconds = 0;  ///< wall-clock (informative; not written to any file)
};

/// Generates every instance of `p` into `out_dir` (created if missing): one
/// bguard-curves v1 file per instance and manifest.json, each written
/// atomically. Group datasets (ABCD, bg-figures, rbg-figures) write one
/// sub-directory per member. `jobs` worker threads (>= 1); output does not
/// depend on it. `progress` (optional) is called after each instance.
/// Throws IoError when a file cannot be written.
WriteSummary write_dataset(const GenParams& p, const std::string& out_dir, int jobs,
                           const std::function<void(const std::string&, std::size_t, std::size_t)>& progress = {});

/// The names a group dataset expands to (empty for a non-group).
std::vector<std::string> group_members(const std::string& name);

/// Distribution statistics of a generated set (a directory with manifest.json,
/// or a directory of such directories): text for the terminal. Throws IoError /
/// InputError.
std::string dataset_stats(const std::string& dir);

}  // namespace bguard::gen
