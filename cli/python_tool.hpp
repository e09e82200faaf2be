// Commands whose work is done in Python (reports/: pandas, matplotlib, sqlite3):
// `bguard report`, `bguard history`, `bguard dashboard` exec python3 on a
// script of reports/, forwarding the arguments and the exit code.
#pragma once

#include <string>

namespace bguard::cli {

/// reports/ of this bguard: $BGUARD_REPORTS_DIR, else next to the build
/// (BUILD/bin/bguard -> SOURCE/reports), else in the source tree it was built
/// from; "" when none holds `probe`.
std::string find_reports_dir(const std::string& probe);

/// Replaces this process with `python3 REPORTS/script argv[1..]`.
/// Returns only on failure: kExitIo when reports/ is not found, kExitInternal
/// when python3 cannot be run (both with a message naming `command`).
int exec_python_tool(const char* command, const std::string& script, int argc, char** argv);

}  // namespace bguard::cli
