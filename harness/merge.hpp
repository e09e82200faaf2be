// `bguard bench merge`: combines the results directories of shards (or of
// runs over disjoint datasets) into one results set.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bguard::harness {

/// Writes out/runs.jsonl with the union of the parts' rows sorted by key (the
/// first part wins when a key repeats; repeats are counted and reported),
/// out/context.json with the first part's header plus "merged_from" (every
/// part's header) and this invocation's context, and copies saved meshes.
/// Returns 0, 2 (a part is not a results directory) or 5 (I/O).
int merge_results(const std::string& out, const std::vector<std::string>& parts, const nlohmann::ordered_json& context);

}  // namespace bguard::harness
