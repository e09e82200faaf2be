// Shared result types of the verifier's checks (issue 3).
//
// A check either certifies its property exactly (passed), certifies that it is
// violated (failed), or could not decide within its budget (undecided).
// "undecided" is never treated as valid.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bguard::verify {

enum class CheckStatus { passed, failed, undecided, not_applicable };
const char* to_string(CheckStatus s);

/// One reason a check did not pass. `code` is a stable machine-readable reason
/// (tests assert on it), `message` is for humans.
struct Finding {
  std::string code;
  std::string message;
  std::int64_t triangle = -1;  ///< offending triangle, or -1
};

struct CheckResult {
  std::string name;
  CheckStatus status = CheckStatus::passed;
  std::vector<Finding> findings;  ///< at most kMaxStoredFindings are kept
  std::size_t finding_count = 0;  ///< all findings, including those not kept
  std::string note;               ///< how the property was certified (or why not applicable)

  static constexpr std::size_t kMaxStoredFindings = 100;

  /// Records a finding; `s` is failed or undecided. failed dominates undecided.
  void add(std::string code, std::string message, std::int64_t triangle = -1,
           CheckStatus s = CheckStatus::failed);
  bool has(const std::string& code) const;
  bool passed() const { return status == CheckStatus::passed || status == CheckStatus::not_applicable; }
};

}  // namespace bguard::verify
