#include "cli/python_tool.hpp"

#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/errors.hpp"
#include "harness/results.hpp"

namespace bguard::cli {

namespace fs = std::filesystem;

std::string find_reports_dir(const std::string& probe) {
  auto ok = [&](const fs::path& d) { return fs::exists(d / probe); };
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

int exec_python_tool(const char* command, const std::string& script, int argc, char** argv) {
  const std::string dir = find_reports_dir(script);
  if (dir.empty()) {
    std::fprintf(stderr, "bguard %s: cannot find reports/%s (set BGUARD_REPORTS_DIR)\n", command, script.c_str());
    return kExitIo;
  }
  std::vector<std::string> args{"python3", (fs::path(dir) / script).string()};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::fflush(stdout);
  ::execvp("python3", cargs.data());
  std::fprintf(stderr, "bguard %s: cannot run python3: %s\n", command, std::strerror(errno));
  return kExitInternal;
}

}  // namespace bguard::cli
