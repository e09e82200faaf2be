// bguard report RESULTS_DIR... --out REPORT_DIR [--kernels KERNELS.json...]
// bguard report --compare BASE_DIR NEW_DIR --out REPORT_DIR [--fail-on-regression]
// The reports are Python (pandas, matplotlib) in reports/; this command runs
// reports/bguard_report.py with python3, forwarding the arguments and the exit
// code (cli/python_tool.hpp says where reports/ is found).
#include "cli/commands.hpp"
#include "cli/python_tool.hpp"

namespace bguard::cli {

int run_report(int argc, char** argv) { return exec_python_tool("report", "bguard_report.py", argc, argv); }

}  // namespace bguard::cli
