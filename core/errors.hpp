// Error types that carry what a user needs to fix the problem, and the
// documented process exit codes they map to (docs/cli.md).
#pragma once

#include <stdexcept>
#include <string>

namespace bguard {

/// Process exit codes of every `bguard` command (documented in docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitInvalidMesh = 1,    ///< verify: mesh invalid or undecided
  kExitUsage = 2,          ///< bad command line
  kExitInvalidInput = 3,   ///< input file content violates the format or Sec. 3.1
  kExitStepFailed = 4,     ///< a meshing step failed (stats name the step)
  kExitIo = 5,             ///< a file could not be read or written
  kExitInternal = 6,       ///< unexpected internal error (a bug)
};

/// A file's content is unusable. `curve` is the 0-based position of the
/// offending curve in the file, or -1 when the problem is not about one curve.
struct InputError : std::runtime_error {
  std::string file;
  long curve = -1;
  std::string curve_id;
  std::string reason;
  InputError(std::string file_, long curve_, std::string curve_id_, std::string reason_)
      : std::runtime_error(compose(file_, curve_, curve_id_, reason_)),
        file(std::move(file_)), curve(curve_), curve_id(std::move(curve_id_)), reason(std::move(reason_)) {}
  static std::string compose(const std::string& f, long c, const std::string& id, const std::string& r) {
    std::string s = f.empty() ? std::string("<input>") : f;
    if (c >= 0) {
      s += ": curve " + std::to_string(c);
      if (!id.empty() && id != std::to_string(c)) s += " (id \"" + id + "\")";
    }
    return s + ": " + r;
  }
};

/// A file could not be opened, read or written.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace bguard
