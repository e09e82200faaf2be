// Small command-line helpers shared by the subcommands.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "core/errors.hpp"

namespace bguard::cli {

/// Takes the value after option argv[i] into `dst` and advances i; false when
/// the option is the last argument (the caller reports the usage error).
inline bool next_value(int argc, char** argv, int& i, std::string& dst) {
  if (i + 1 >= argc) return false;
  dst = argv[++i];
  return true;
}

/// A whole decimal integer in [lo, hi] (no sign, no trailing text), or nullopt.
inline std::optional<unsigned long long> parse_count(const std::string& v, unsigned long long lo,
                                                     unsigned long long hi) {
  if (v.empty() || v[0] < '0' || v[0] > '9') return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const unsigned long long k = std::strtoull(v.c_str(), &end, 10);
  if (*end || errno != 0 || k < lo || k > hi) return std::nullopt;
  return k;
}

/// Runs `f` (the command's reading or writing of files). An IoError becomes
/// "<command>: <what>" on stderr and kExitIo, an InputError
/// "<command>: <input_label><what>" and kExitInvalidInput (documented exit
/// codes, core/errors.hpp); nullopt when f returned normally.
template <class F>
std::optional<int> exit_on_file_errors(const char* command, F&& f, const char* input_label = "") {
  try {
    f();
  } catch (const IoError& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return kExitIo;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s%s\n", command, input_label, e.what());
    return kExitInvalidInput;
  }
  return std::nullopt;
}

}  // namespace bguard::cli
