// Runs a shell command line (stdout and stderr together) for the tests of
// the command-line tools: exit code and output.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace bguard::test {

struct CmdResult {
  int code;  ///< exit code, -1 when the process did not exit normally
  std::string out;
};

inline CmdResult run_command(const std::string& command_line) {
  const std::string cmd = command_line + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return {-1, "popen failed"};
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  const int st = pclose(f);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace bguard::test
