// A memory budget for long constructions: exceeding it is a clean failure of
// the running step (exit 4, with the reason) rather than the kernel's OOM
// killer or GMP's abort on a failed allocation. Exact meshes of extreme
// inputs need gigabytes (docs/design.md, "Numbers and limits").
#pragma once

#include <cstddef>
#include <string>

namespace bguard {

/// Resident set size of this process in bytes (Linux /proc/self/statm; 0 if unknown).
std::size_t resident_bytes();

/// Physical memory of the machine in bytes (0 if unknown).
std::size_t physical_memory_bytes();

/// "3.2 GiB"-style text.
std::string bytes_text(std::size_t bytes);

/// Checks the resident size against a limit, cheaply: the system is asked
/// only every `stride` calls of exceeded().
class MemoryBudget {
 public:
  /// limit 0: three quarters of the physical memory, and 60 % of an
  /// address-space limit (RLIMIT_AS) if one is set.
  explicit MemoryBudget(std::size_t limit = 0, unsigned stride = 256);
  bool exceeded();
  std::size_t limit() const { return limit_; }
  /// "the memory budget of 17.6 GiB (--max-memory) is exceeded (resident 17.7 GiB)"
  std::string reason() const;

 private:
  std::size_t limit_;
  unsigned stride_, calls_ = 0;
  std::size_t last_ = 0;
};

}  // namespace bguard
