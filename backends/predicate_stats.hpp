// Counters of filtered predicates (after geogram's log_invoke / log_exact):
// how often a predicate was called and how often the floating-point filter
// could not decide and the exact fallback ran. The fallback rate is a
// reported figure (stats JSON), not a hidden cost.
#pragma once

#include <cstdint>

namespace bguard {

struct PredicateStats {
  std::uint64_t invocations = 0;
  std::uint64_t exact_fallbacks = 0;
};

/// Per-thread counters; the pipeline resets them at the start of a run and
/// reads them at the end (one run per thread at a time).
inline PredicateStats& predicate_stats() {
  thread_local PredicateStats s;
  return s;
}

}  // namespace bguard
