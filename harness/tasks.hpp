// The work of a benchmark run: instances x backends x mu, its keys and shards.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harness/instances.hpp"

namespace bguard::harness {

/// One run: an instance meshed by one backend with one mu, then verified.
struct Task {
  Instance instance;
  std::string backend;  ///< "exact" | "float"
  std::string mu;       ///< mu as written on the command line (e.g. "1e-2"); the key uses it verbatim
  bool save_mesh = false;  ///< keep the mesh (and per-element quality) for the report's pictures

  /// "DATASET/INSTANCE|BACKEND|MU": identifies a row in runs.jsonl (resume, merge, compare).
  std::string key() const;
};

/// Every combination, in dataset, instance, backend, mu order. The first
/// `save_meshes` instances of each dataset get save_mesh. Throws IoError if two
/// tasks would share a key (two folders with the same dataset and file names).
std::vector<Task> make_tasks(const std::vector<std::vector<Instance>>& datasets, const std::vector<std::string>& backends,
                             const std::vector<std::string>& mus, int save_meshes);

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
