// bguard history add RESULTS_DIR... --db HISTORY.sqlite | list --db H | upgrade --db H
// The run history is an SQLite database kept by reports/history_db.py (Python's
// sqlite3 module: transactions, and pandas reads the file directly); this
// command runs it with python3, forwarding the arguments and the exit code.
#include "cli/commands.hpp"
#include "cli/python_tool.hpp"

namespace bguard::cli {

int run_history(int argc, char** argv) { return exec_python_tool("history", "history_db.py", argc, argv); }

}  // namespace bguard::cli
