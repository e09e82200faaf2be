// bguard dashboard --db HISTORY.sqlite --out SITE [--baseline COMMIT] [--threshold PCT]
//                  [--fail-on-regression PCT]
// The static site is drawn by reports/dashboard.py (pandas, matplotlib); this
// command runs it with python3, forwarding the arguments and the exit code.
#include "cli/commands.hpp"
#include "cli/python_tool.hpp"

namespace bguard::cli {

int run_dashboard(int argc, char** argv) { return exec_python_tool("dashboard", "dashboard.py", argc, argv); }

}  // namespace bguard::cli
