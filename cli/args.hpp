// Small command-line helpers shared by the subcommands.
#pragma once

#include <string>

namespace bguard::cli {

/// Takes the value after option argv[i] into `dst` and advances i; false when
/// the option is the last argument (the caller reports the usage error).
inline bool next_value(int argc, char** argv, int& i, std::string& dst) {
  if (i + 1 >= argc) return false;
  dst = argv[++i];
  return true;
}

}  // namespace bguard::cli
