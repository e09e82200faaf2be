// The work of a benchmark run: instances x variants (construction x backend x
// o-point x mu, backends/variant.hpp), its keys and shards.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "backends/variant.hpp"
#include "harness/instances.hpp"

namespace bguard::harness {

/// One run: an instance meshed with one variant (construction, backend, o-point, mu), then verified.
struct Task {
  Instance instance;
  Variant variant;         ///< variant.mu as written on the command line (e.g. "1e-2"); the key uses it verbatim
  bool save_mesh = false;  ///< keep the mesh (and per-element quality) for the report's pictures

  /// "DATASET/INSTANCE|VARIANT|MU" with VARIANT = Variant::name() (e.g. "bg/exact",
  /// "rbg/float+o=p0"): identifies a row in runs.jsonl (resume, merge, compare).
  std::string key() const;
};

/// Row key of (dataset, instance, variant): as Task::key().
std::string variant_key(const std::string& dataset, const std::string& instance, const Variant& v);

/// The variants of a run: the cross product constructions x backends x o-points
/// x mus, in that nesting order. The only place the command line's lists become
/// variants; every variant gets the one `step3` option (bench run --step3). `bg` ignores o (RBG Def. 5 has no counterpart in BG), so bg gets the
/// default o-point only (no duplicate runs under other names).
std::vector<Variant> make_variants(const std::vector<ConstructionId>& constructions,
                                   const std::vector<std::string>& backends, const std::vector<OPoint>& o_points,
                                   const std::vector<std::string>& mus, const Step3Option& step3 = {});

/// Every (instance, variant), in dataset, instance, variant order. The first
/// `save_meshes` instances of each dataset get save_mesh. Throws IoError if two
/// tasks would share a key (two folders with the same dataset and file names).
std::vector<Task> make_tasks(const std::vector<std::vector<Instance>>& datasets, const std::vector<Variant>& variants,
                             int save_meshes);

/// The file name of a saved mesh: "INSTANCE.CONSTRUCTION.BACKEND[.o-POINT].muMU.mesh.json"
/// ('/' and '+' of the variant name become '.', '=' becomes '-').
std::string mesh_file_name(const Task& t);

/// Part k (1-based) of n.
struct Shard {
  int k = 1, n = 1;
};

/// Parses "K/N" with 1 <= K <= N; nullopt otherwise.
std::optional<Shard> parse_shard(const std::string& text);

/// 64-bit FNV-1a of the key. Deterministic on every machine and independent of
/// the other tasks, so a shard's share does not move when a dataset grows.
std::uint64_t key_hash(const std::string& key);

/// True iff the task with `key` belongs to shard s: key_hash(key) % n == k - 1.
inline bool in_shard(const std::string& key, const Shard& s) {
  return key_hash(key) % std::uint64_t(s.n) == std::uint64_t(s.k - 1);
}

/// Splits "a,b,c" (empty items dropped).
std::vector<std::string> split_list(const std::string& text);

}  // namespace bguard::harness
