// bguard report RESULTS_DIR... --out REPORT_DIR [--kernels KERNELS.json...]
// bguard report --compare BASE_DIR NEW_DIR --out REPORT_DIR [--fail-on-regression]
// The reports are Python (pandas, matplotlib) in reports/; this command runs
// reports/bguard_report.py with python3, forwarding the arguments and the exit
// code. reports/ is found via $BGUARD_REPORTS_DIR, else next to the build
// (BUILD/bin/bguard -> SOURCE/reports), else in the source tree it was built from.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/errors.hpp"
#include "harness/results.hpp"

namespace bguard::cli {

namespace {

namespace fs = std::filesystem;

std::string find_reports_dir() {
  auto ok = [](const fs::path& d) { return fs::exists(d / "bguard_report.py"); };
  if (const char* e = std::getenv("BGUARD_REPORTS_DIR"); e && *e) return ok(e) ? std::string(e) : "";
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    buf[n] = 0;
    const fs::path exe(buf);
    for (const fs::path& d : {exe.parent_path().parent_path().parent_path() / "reports",
                              exe.parent_path().parent_path() / "reports"})
      if (ok(d)) return d.string();
  }
  const fs::path src = fs::path(harness::source_dir()) / "reports";
  return ok(src) ? src.string() : "";
}

}  // namespace

int run_report(int argc, char** argv) {
  const std::string dir = find_reports_dir();
  if (dir.empty()) {
    std::fprintf(stderr, "bguard report: cannot find reports/bguard_report.py (set BGUARD_REPORTS_DIR)\n");
    return kExitIo;
  }
  const std::string script = (fs::path(dir) / "bguard_report.py").string();
  std::vector<std::string> args{"python3", script};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::fflush(stdout);
  ::execvp("python3", cargs.data());
  std::perror("bguard report: cannot run python3");
  return kExitInternal;
}

}  // namespace bguard::cli
