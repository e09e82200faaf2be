#include "core/memory_budget.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace bguard {

std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long size = 0, resident = 0;
  const int n = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  return n == 2 ? std::size_t(resident) * std::size_t(::sysconf(_SC_PAGESIZE)) : 0;
}

std::size_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : 0;
}

std::string bytes_text(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / double(1ull << 30));
  return buf;
}

MemoryBudget::MemoryBudget(std::size_t limit, unsigned stride) : limit_(limit), stride_(stride ? stride : 1) {
  if (limit_ == 0) {
    limit_ = physical_memory_bytes() / 4 * 3;
    // Under an address-space limit (ulimit -v, the bench driver's --memory)
    // an allocation fails long before the resident size reaches it, and GMP
    // aborts on a failed allocation: stay well below.
    rlimit rl{};
    if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
      limit_ = std::min<std::size_t>(limit_, std::size_t(rl.rlim_cur) / 10 * 6);
  }
}

bool MemoryBudget::exceeded() {
  if (limit_ == 0 || ++calls_ % stride_ != 0) return false;
  last_ = resident_bytes();
  return last_ > limit_;
}

std::string MemoryBudget::reason() const {
  return "the memory budget of " + bytes_text(limit_) + " (--max-memory) is exceeded (resident " + bytes_text(last_) +
         "); exact constructions grow with the bisection depth (docs/design.md, \"Numbers and limits\")";
}

}  // namespace bguard
