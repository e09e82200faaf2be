// The context header of a results directory (issue 5: commit, build type,
// compiler, host, CPU, date, command line), so that every number in a report
// can be traced to the code and the machine that produced it.
#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

#include "harness/results.hpp"

namespace bguard::harness {

namespace {

std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=,:+@%") ==
                        std::string::npos)
    return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// First line of a command's stdout, "" if it fails.
std::string run_text(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    if (std::fgets(buf, sizeof buf, p)) out = buf;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  return "unknown";
}

}  // namespace

nlohmann::ordered_json make_context(int argc, char** argv) {
  nlohmann::ordered_json c;
  c["commit"] = BGUARD_GIT_COMMIT;  // at configure time of this build
  const std::string src = BGUARD_SOURCE_DIR;
  const std::string head = run_text("git -C '" + src + "' rev-parse --short=12 HEAD 2>/dev/null");
  if (!head.empty()) {
    c["source_commit"] = head;
    c["source_dirty"] = !run_text("git -C '" + src + "' status --porcelain --untracked-files=no 2>/dev/null").empty();
  }
  c["build_type"] = BGUARD_BUILD_TYPE;
  c["compiler"] = BGUARD_COMPILER;
  utsname u{};
  if (::uname(&u) == 0) {
    c["host"] = u.nodename;
    c["os"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  }
  c["cpu"] = cpu_model();
  c["cpus"] = std::thread::hardware_concurrency();
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  c["date"] = date;
  std::string cmd;
  for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + shell_quote(argv[i]);
  c["command_line"] = cmd;
  return c;
}

}  // namespace bguard::harness
