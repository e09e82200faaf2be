#include "harness/driver.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "core/errors.hpp"
#include "harness/instances.hpp"
#include "harness/results.hpp"
#include "harness/worker.hpp"

namespace bguard::harness {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

/// Keeps at most the last `cap` bytes of a stream (worker stderr can be long).
void append_capped(std::string& buf, const char* data, std::size_t n, std::size_t cap) {
  buf.append(data, n);
  if (buf.size() > cap) buf.erase(0, buf.size() - cap);
}

struct Running {
  Task task;
  int out_fd = -1, err_fd = -1;
  std::string out, err;
  Clock::time_point start;
  bool timed_out = false;
  std::string mesh_path;
};

/// Drains a non-blocking fd; returns false at EOF or error.
bool drain(int& fd, std::string& buf, std::size_t cap) {
  if (fd < 0) return false;
  char tmp[8192];
  for (;;) {
    const ssize_t n = ::read(fd, tmp, sizeof tmp);
    if (n > 0) { append_capped(buf, tmp, std::size_t(n), cap); continue; }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
    ::close(fd);
    fd = -1;
    return false;
  }
}

std::string mesh_path_for(const DriverOptions& opt, const Task& t) {
  return (fs::path(opt.out) / "meshes" / t.instance.dataset / mesh_file_name(t)).string();
}

pid_t spawn(const DriverOptions& opt, Running& r) {
  int outp[2], errp[2];
  if (::pipe2(outp, O_CLOEXEC) != 0) return -1;
  if (::pipe2(errp, O_CLOEXEC) != 0) { ::close(outp[0]); ::close(outp[1]); return -1; }
  std::vector<std::string> args{opt.exe, "bench", "worker", "--dataset", r.task.instance.dataset,
                                "--instance", r.task.instance.name, "--file", r.task.instance.file,
                                "--construction", to_string(r.task.variant.construction),
                                "--backend", r.task.variant.backend,
                                "--o-point", to_string(r.task.variant.o_point), "--mu", r.task.variant.mu};
  if (r.task.variant.step3.refine) { args.push_back("--step3"); args.push_back(r.task.variant.step3.text()); }
  if (!r.mesh_path.empty()) { args.push_back("--mesh-out"); args.push_back(r.mesh_path); }
  if (!opt.optimize.empty()) { args.push_back("--optimize"); args.push_back(opt.optimize); }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: die with the driver (a SIGKILLed driver must not leave hung
    // workers behind), limits, then exec the worker.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(outp[1], 1);
    ::dup2(errp[1], 2);
    const int dn = ::open("/dev/null", O_RDONLY);
    if (dn >= 0) ::dup2(dn, 0);
    if (opt.memory_bytes > 0) {
      rlimit rl{rlim_t(opt.memory_bytes), rlim_t(opt.memory_bytes)};
      ::setrlimit(RLIMIT_AS, &rl);
    }
    rlimit core{0, 0};  // a crashing worker is a result row, not a core file
    ::setrlimit(RLIMIT_CORE, &core);
    ::signal(SIGINT, SIG_IGN);  // the driver decides; Ctrl-C reaches the whole group
    ::execv(opt.exe.c_str(), argv.data());
    // The row's reason then names the cause (e.g. the binary was being rebuilt).
    const std::string msg = "cannot exec the worker " + opt.exe + ": " + std::strerror(errno) + "\n";
    (void)!::write(2, msg.data(), msg.size());
    ::_exit(127);
  }
  ::close(outp[1]);
  ::close(errp[1]);
  if (pid < 0) { ::close(outp[0]); ::close(errp[0]); return -1; }
  r.out_fd = outp[0];
  r.err_fd = errp[0];
  ::fcntl(r.out_fd, F_SETFL, ::fcntl(r.out_fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(r.err_fd, F_SETFL, ::fcntl(r.err_fd, F_GETFL) | O_NONBLOCK);
  r.start = Clock::now();
  return pid;
}

std::string last_line(const std::string& s) {
  std::size_t end = s.size();
  while (end > 0 && (s[end - 1] == '\n' || s[end - 1] == '\r')) --end;
  const std::size_t b = s.rfind('\n', end == 0 ? 0 : end - 1);
  return s.substr(b == std::string::npos ? 0 : b + 1, end - (b == std::string::npos ? 0 : b + 1));
}

std::string one_line(std::string s, std::size_t cap = 400) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (s.size() > cap) s = "..." + s.substr(s.size() - cap);
  return s;
}

std::string fmt_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  char b[64];
  const long t = long(s + 0.5);
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(b, sizeof b, "%lds", t);
  return b;
}

}  // namespace

std::optional<std::uint64_t> parse_memory(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(text, &pos);
  } catch (...) {
    return std::nullopt;
  }
  if (!(v >= 0)) return std::nullopt;
  std::string suf = text.substr(pos);
  if (!suf.empty() && (suf.back() == 'b' || suf.back() == 'B') && suf.size() == 2) suf.pop_back();
  double mult = 1024.0 * 1024.0;  // plain number: MiB
  if (suf == "K" || suf == "k") mult = 1024.0;
  else if (suf == "M" || suf == "m") mult = 1024.0 * 1024.0;
  else if (suf == "G" || suf == "g") mult = 1024.0 * 1024.0 * 1024.0;
  else if (suf == "B" || suf == "b") mult = 1;
  else if (!suf.empty()) return std::nullopt;
  return std::uint64_t(v * mult);
}

nlohmann::ordered_json classify_worker(const Task& t, const std::string& out, const std::string& err, int status,
                                       bool timed_out, const DriverOptions& opt) {
  const auto& in = t.instance;
  auto fail = [&](const std::string& kind, const std::string& reason) {
    return failure_row(in.dataset, in.name, in.file, t.variant, kind, reason);
  };
  const std::string err_tail = one_line(err);
  if (timed_out) {
    char b[128];
    std::snprintf(b, sizeof b, "timeout: killed after %.0f s wall clock", opt.timeout_s);
    return fail("timeout", b);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      auto row = nlohmann::ordered_json::parse(last_line(out));
      if (row.is_object() && row.value("key", "") == t.key()) return row;
      return fail("crash", "worker printed a row for another run: " + one_line(last_line(out), 200));
    } catch (const nlohmann::json::exception&) {
      return fail("crash", "worker exited 0 without a result row; stderr: " + err_tail);
    }
  }
  const std::string mem_text =
      opt.memory_bytes ? "memory limit of " + std::to_string(opt.memory_bytes >> 20) + " MiB" : "available memory";
  if (WIFEXITED(status) && WEXITSTATUS(status) == kWorkerOutOfMemory)
    return fail("oom", "out of memory: exceeded the " + mem_text + " (std::bad_alloc)");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    // GMP aborts ("GNU MP: Cannot allocate memory") instead of throwing.
    if (sig == SIGABRT && (err.find("Cannot allocate memory") != std::string::npos ||
                           err.find("bad_alloc") != std::string::npos))
      return fail("oom", "out of memory: exceeded the " + mem_text + " (allocation abort)");
    if (sig == SIGKILL) return fail("crash", "worker killed by SIGKILL (not by the driver: kernel OOM killer?)");
    std::string r = std::string("crash: worker died of signal ") + std::to_string(sig) + " (" + ::strsignal(sig) + ")";
    if (!err_tail.empty()) r += "; stderr: " + err_tail;
    return fail("crash", r);
  }
  return fail("crash", "worker exited with code " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                           (err_tail.empty() ? "" : "; stderr: " + err_tail));
}

int run_driver(const DriverOptions& opt, const nlohmann::ordered_json& context) {
  std::vector<std::vector<Instance>> sets;
  std::vector<Task> tasks;
  const std::vector<Variant> variants = make_variants(opt.constructions, opt.backends, opt.o_points, opt.mus, opt.step3);
  try {
    for (const auto& d : opt.datasets) sets.push_back(list_dataset(d));
    tasks = make_tasks(sets, variants, opt.save_meshes);
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard bench run: %s\n", e.what());
    return kExitUsage;
  }
  std::vector<Task> mine;
  for (auto& t : tasks)
    if (in_shard(t.key(), opt.shard)) mine.push_back(std::move(t));

  std::error_code ec;
  fs::create_directories(opt.out, ec);
  if (ec) {
    std::fprintf(stderr, "bguard bench run: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
    return kExitIo;
  }
  const std::string runs_path = (fs::path(opt.out) / kRunsFile).string();
  std::size_t torn = 0;
  const auto existing = read_rows(runs_path, &torn);
  const auto done_keys = row_keys(existing);
  std::size_t failures = 0, already = 0;
  // Failures so far: of this invocation's runs only (a results directory can
  // hold rows of other datasets or variants, run by other invocations).
  std::set<std::string> mine_keys;
  for (const auto& t : mine) mine_keys.insert(t.key());
  for (const auto& r : existing)
    if (mine_keys.count(r["key"].get<std::string>()) && r.value("outcome", "") != "success") ++failures;
  std::vector<Task> pending;
  for (auto& t : mine)
    if (done_keys.count(t.key())) ++already;
    else pending.push_back(std::move(t));

  std::vector<std::string> construction_texts, o_point_texts, variant_names;
  for (const auto c : opt.constructions) construction_texts.emplace_back(to_string(c));
  for (const auto o : opt.o_points) o_point_texts.emplace_back(to_string(o));
  for (const auto& v : variants) variant_names.push_back(v.name() + "|" + v.mu);
  nlohmann::json options = {{"datasets", opt.datasets}, {"constructions", construction_texts},
                            {"backends", opt.backends}, {"o_points", o_point_texts}, {"mu", opt.mus},
                            {"variants", variant_names},
                            {"jobs", opt.jobs}, {"timeout_s", opt.timeout_s}, {"memory_bytes", opt.memory_bytes},
                            {"shard", std::to_string(opt.shard.k) + "/" + std::to_string(opt.shard.n)},
                            {"tasks_in_shard", mine.size()}, {"tasks_total", tasks.size()},
                            {"resumed_rows", already}};
  std::unique_ptr<RowWriter> writer;
  try {
    write_context(opt.out, context, options);
    writer = std::make_unique<RowWriter>(opt.out);
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard bench run: %s\n", e.what());
    return kExitIo;
  }
  const std::size_t total = already + pending.size();
  if (opt.progress)
    std::fprintf(stderr, "bguard bench run: %zu runs in shard %d/%d (%zu already done, %zu to run), %d jobs -> %s\n",
                 total, opt.shard.k, opt.shard.n, already, pending.size(), opt.jobs, opt.out.c_str());

  struct sigaction sa{};
  sa.sa_handler = on_stop_signal;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  std::map<pid_t, Running> running;
  std::size_t next = 0, done_now = 0;
  const auto t0 = Clock::now();
  auto last_print = t0 - std::chrono::hours(1);
  std::size_t last_printed_done = std::size_t(-1);
  const bool tty = ::isatty(2);
  auto progress = [&](bool force) {
    if (!opt.progress) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_print).count();
    if (!force && since < (tty ? 0.5 : 10.0)) return;
    if (force && last_printed_done == done_now) return;  // the final line is already on screen
    last_printed_done = done_now;
    last_print = now;
    const double el = std::chrono::duration<double>(now - t0).count();
    const double rate = el > 0 ? double(done_now) / el : 0;
    const std::size_t d = already + done_now;
    const double eta = rate > 0 ? double(total - d) / rate : -1;
    std::fprintf(stderr, "%s[bench] %zu/%zu (%.1f%%) | %.2f runs/s | elapsed %s | ETA %s | failures %zu | running %zu%s",
                 tty ? "\r" : "", d, total, total ? 100.0 * double(d) / double(total) : 100.0, rate,
                 fmt_duration(el).c_str(), d == total ? "0s" : fmt_duration(eta).c_str(), failures, running.size(),
                 tty ? "   " : "\n");
    std::fflush(stderr);
  };
  int rc = kExitOk;
  while ((next < pending.size() || !running.empty()) && !g_stop) {
    while (next < pending.size() && int(running.size()) < std::max(1, opt.jobs) && !g_stop) {
      Running r;
      r.task = pending[next++];
      if (r.task.save_mesh) {
        r.mesh_path = mesh_path_for(opt, r.task);
        fs::create_directories(fs::path(r.mesh_path).parent_path(), ec);
      }
      const pid_t pid = spawn(opt, r);
      if (pid < 0) {
        std::fprintf(stderr, "bguard bench run: cannot start a worker: %s\n", std::strerror(errno));
        rc = kExitInternal;
        g_stop = true;
        break;
      }
      running.emplace(pid, std::move(r));
    }
    std::vector<pollfd> fds;
    for (auto& [pid, r] : running) {
      if (r.out_fd >= 0) fds.push_back({r.out_fd, POLLIN, 0});
      if (r.err_fd >= 0) fds.push_back({r.err_fd, POLLIN, 0});
    }
    ::poll(fds.data(), fds.size(), 100);
    const auto now = Clock::now();
    for (auto& [pid, r] : running) {
      drain(r.out_fd, r.out, 1 << 24);
      drain(r.err_fd, r.err, 4096);
      if (!r.timed_out && std::chrono::duration<double>(now - r.start).count() > opt.timeout_s) {
        ::kill(pid, SIGKILL);
        r.timed_out = true;
      }
    }
    for (;;) {
      int status = 0;
      rusage ru{};
      const pid_t pid = ::wait4(-1, &status, WNOHANG, &ru);
      if (pid <= 0) break;
      auto it = running.find(pid);
      if (it == running.end()) continue;
      Running& r = it->second;
      // The worker is gone: read what is left in its pipes.
      if (r.out_fd >= 0) ::fcntl(r.out_fd, F_SETFL, ::fcntl(r.out_fd, F_GETFL) & ~O_NONBLOCK);
      if (r.err_fd >= 0) ::fcntl(r.err_fd, F_SETFL, ::fcntl(r.err_fd, F_GETFL) & ~O_NONBLOCK);
      while (drain(r.out_fd, r.out, 1 << 24)) {}
      while (drain(r.err_fd, r.err, 4096)) {}
      auto row = classify_worker(r.task, r.out, r.err, status, r.timed_out, opt);
      row["worker"] = {{"wall_ms", std::chrono::duration<double, std::milli>(Clock::now() - r.start).count()},
                       {"max_rss_mb", double(ru.ru_maxrss) / 1024.0},
                       {"exit_code", WIFEXITED(status) ? WEXITSTATUS(status) : -1},
                       {"signal", WIFSIGNALED(status) ? WTERMSIG(status) : 0}};
      if (row.contains("mesh_file") && row["mesh_file"].is_string())
        row["mesh_file"] = fs::relative(row["mesh_file"].get<std::string>(), opt.out, ec).string();
      try {
        writer->append(row.dump());
      } catch (const IoError& e) {
        std::fprintf(stderr, "\nbguard bench run: %s\n", e.what());
        rc = kExitIo;
        g_stop = true;
      }
      if (row.value("outcome", "") != "success") ++failures;
      ++done_now;
      running.erase(it);
      progress(false);
    }
  }
  if (g_stop) {
    for (auto& [pid, r] : running) ::kill(pid, SIGKILL);
    for (auto& [pid, r] : running) {
      ::waitpid(pid, nullptr, 0);
      if (r.out_fd >= 0) ::close(r.out_fd);
      if (r.err_fd >= 0) ::close(r.err_fd);
    }
    progress(true);
    finish_context(opt.out, std::chrono::duration<double>(Clock::now() - t0).count(), done_now, false);
    if (tty && opt.progress) std::fprintf(stderr, "\n");
    if (rc == kExitOk) {
      std::fprintf(stderr, "bguard bench run: interrupted; rerun the same command to resume\n");
      rc = 130;
    }
    return rc;
  }
  progress(true);
  finish_context(opt.out, std::chrono::duration<double>(Clock::now() - t0).count(), done_now, rc == kExitOk);
  if (tty && opt.progress) std::fprintf(stderr, "\n");
  if (opt.progress)
    std::fprintf(stderr, "bguard bench run: %zu runs, %zu failures, wall %.1f s -> %s\n", total, failures,
                 std::chrono::duration<double>(Clock::now() - t0).count(), runs_path.c_str());
  return rc;
}

}  // namespace bguard::harness
