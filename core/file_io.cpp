#include "core/file_io.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace bguard {

namespace {

// The temporary file being written, removed by a terminating signal (Ctrl-C,
// a timeout's SIGTERM) so that an interrupted write leaves nothing behind.
// SIGKILL cannot be caught: then the ".tmp.PID" file stays, but never a
// partial file at the output path.
char g_tmp[4096];
volatile std::sig_atomic_t g_tmp_set = 0;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_tmp_and_reraise(int sig) {
  if (g_tmp_set) ::unlink(g_tmp);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

/// Registers `tmp` for removal on a terminating signal while alive.
class TmpGuard {
 public:
  explicit TmpGuard(const std::string& tmp) {
    if (tmp.size() >= sizeof g_tmp) return;
    std::memcpy(g_tmp, tmp.c_str(), tmp.size() + 1);
    g_tmp_set = 1;
    struct sigaction sa {};
    sa.sa_handler = remove_tmp_and_reraise;
    sigemptyset(&sa.sa_mask);
    for (std::size_t i = 0; i < std::size(kSignals); ++i) ::sigaction(kSignals[i], &sa, &old_[i]);
    armed_ = true;
  }
  ~TmpGuard() {
    if (!armed_) return;
    for (std::size_t i = 0; i < std::size(kSignals); ++i) ::sigaction(kSignals[i], &old_[i], nullptr);
    g_tmp_set = 0;
  }
  TmpGuard(const TmpGuard&) = delete;
  TmpGuard& operator=(const TmpGuard&) = delete;

 private:
  struct sigaction old_[std::size(kSignals)] {};
  bool armed_ = false;
};

}  // namespace

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path + ": read error");
  return ss.str();
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_file_atomically(path, [&](std::ostream& out) { out.write(content.data(), std::streamsize(content.size())); });
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& produce) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const TmpGuard guard(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path + ": cannot open for writing");
    try {
      produce(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw IoError(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot rename temporary file into place");
  }
}

}  // namespace bguard
