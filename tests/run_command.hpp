// Runs a shell command line (stdout and stderr together) for the tests of
// the command-line tools: exit code, output and wall time.
#pragma once

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>

namespace bguard::test {

struct CmdResult {
  int code = -1;       ///< exit code; 128 + signal when killed (as a shell reports it)
  std::string output;  ///< stdout + stderr
  double seconds = 0;  ///< wall time
};

inline CmdResult run_command(const std::string& command_line) {
  CmdResult r;
  const std::string cmd = command_line + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace bguard::test
