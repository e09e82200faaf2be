// bguard gen clipart --source openclipart (datasets_gen/clipart.hpp).
//
// Every file is converted in its own forked process: the SVG import has its
// own limits (size, elements, segments, depth; core/svg_import.hpp), and
// the process adds a wall-clock limit and RLIMIT_AS, so a file that is slow
// or large in the clean-up (which has budgets, not hard limits) becomes a
// manifest row ("timeout", "oom", "crash") and the conversion goes on.
#include "datasets_gen/clipart.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/input_checks.hpp"
#include "core/svg_import.hpp"
#include "datasets_gen/prng.hpp"

namespace bguard::gen {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// A short class of a rejection message, for the summary's "rejected by
/// reason" (the row keeps the full message).
std::string reason_class(const std::string& why) {
  static const std::pair<const char*, const char*> table[] = {
      {"nothing to import", "nothing to import (no filled shape)"},
      {"nothing left", "nothing left after the clean-up"},
      {"no closed", "no closed loop"},
      {"malformed XML", "malformed XML"},
      {"external resource", "external resource refused"},
      {"external entity", "external entity refused"},
      {"above the SVG import limit", "file too large"},
      {"elements", "element limit"},
      {"segments", "segment limit"},
      {"nesting", "nesting limit"},
      {"recursive", "recursive <use>"},
      {"not an SVG document", "not an SVG document"},
      {"relative length unit", "unsupported length unit"},
      {"bad length", "bad length"},
      {"transform", "bad transform"},
      {"path data", "bad path data"},
      {"not finite", "non-finite number"},
      {"cannot read", "unreadable"},
  };
  for (const auto& [key, cls] : table)
    if (why.find(key) != std::string::npos) return cls;
  return "other";
}


json row_json(const ClipartRow& r) {
  json e;
  e["source"] = r.source;
  e["file"] = r.file.empty() ? json(nullptr) : json(r.file);
  e["status"] = r.status;
  if (r.status != "ok") {
    e["reason_class"] = r.reason_class;
    e["reason"] = r.reason;
  }
  e["curves_in"] = r.curves_in;
  e["curves_out"] = r.curves_out;
  e["rational_out"] = r.rational_out;
  if (r.approximated_arcs) e["approximated_arcs"] = r.approximated_arcs;
  e["degrees"] = r.degrees;
  e["changes"] = r.changes;
  e["violations_before"] = r.violations_before;
  e["notes"] = r.notes;
  e["ms"] = r.ms;
  e["wall_ms"] = r.wall_ms;
  e["cpu_ms"] = r.cpu_ms;
  return e;
}

ClipartRow row_from_json(const json& e) {
  ClipartRow r;
  r.source = e.value("source", "");
  if (e.contains("file") && e["file"].is_string()) r.file = e["file"].get<std::string>();
  r.status = e.value("status", "rejected");
  r.reason_class = e.value("reason_class", "");
  r.reason = e.value("reason", "");
  r.curves_in = e.value("curves_in", std::size_t(0));
  r.curves_out = e.value("curves_out", std::size_t(0));
  r.rational_out = e.value("rational_out", std::size_t(0));
  r.approximated_arcs = e.value("approximated_arcs", std::size_t(0));
  r.degrees = e.value("degrees", std::vector<std::size_t>{});
  r.changes = e.value("changes", std::map<std::string, std::size_t>{});
  r.violations_before = e.value("violations_before", std::map<std::string, std::size_t>{});
  r.notes = e.value("notes", std::map<std::string, std::size_t>{});
  r.ms = e.value("ms", 0.0);
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  return v[i];
}

/// A file-name stem unique among the instances: the SVG's stem (characters
/// outside [A-Za-z0-9._-] as '_'), with "_2", "_3", ... on repeats.
std::vector<std::string> instance_names(const std::vector<std::string>& files) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const auto& f : files) {
    std::string s = fs::path(f).stem().string();
    for (char& c : s)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
    if (s.empty()) s = "file";
    std::string name = s;
    for (int k = 2; !used.insert(name).second; ++k) name = s + "_" + std::to_string(k);
    out.push_back(name);
  }
  return out;
}

}  // namespace

std::string openclipart_dir() {
  // dpkg's own file list (the package's install path is Debian's choice).
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen("dpkg -L openclipart-svg 2>/dev/null", "r"), ::pclose);
  if (!p) return "";
  std::string common;
  bool any = false;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p.get())) {
    std::string line(buf.data());
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (line.size() < 4 || line.compare(line.size() - 4, 4, ".svg") != 0) continue;
    const std::string dir = fs::path(line).parent_path().string();
    if (!any) {
      common = dir;
      any = true;
      continue;
    }
    // Longest common directory prefix.
    while (!common.empty() && !(dir == common || (dir.size() > common.size() && dir.compare(0, common.size(), common) == 0 &&
                                                  dir[common.size()] == '/')))
      common = fs::path(common).parent_path().string();
  }
  return any && fs::is_directory(common) ? common : "";
}

std::vector<std::string> list_svg_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("clip-art source '" + dir + "' is not a directory");
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file(ec) && has_svg_extension(it->path().string())) out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

ClipartRow convert_clipart_file(const std::string& svg, const std::string& out_path, clean::RationalMode arcs,
                                clean::CoordinateMode coordinates) {
  ClipartRow row;
  row.source = svg;
  const auto t0 = Clock::now();
  auto reject = [&](const std::string& why) {
    row.status = "rejected";
    row.reason = why;
    row.reason_class = reason_class(why);
  };
  try {
    // The fill mode of `bguard import svg`: the filled regions with their
    // own rules; what is not read (strokes, ...) is a note, never mis-read.
    const clean::SvgCleanInput in = clean::read_svg_for_clean(svg);
    for (const auto& [kind, e] : in.notes.kinds) row.notes[kind] = e.count;
    row.curves_in = in.set.curves.size();
    clean::CleanOptions co;
    co.rational = arcs;
    co.coordinates = coordinates;
    const clean::CleanResult r = clean::clean_curves(in.set, in.loops, in.rules, co);
    row.changes = r.counts;
    if (const auto it = r.counts.find("rational_approximated"); it != r.counts.end()) row.approximated_arcs = it->second;
    row.violations_before = r.violations_before;
    if (!r.passes_after) {
      // clean_curves guarantees the check by construction (clean/clean.hpp).
      reject(svg + ": internal: the cleaned curves fail the BG Sec. 3.1 check");
    } else if (r.set.curves.empty()) {
      reject(svg + ": nothing left after the clean-up (every curve dropped or rejected)");
    } else {
      row.curves_out = r.set.curves.size();
      std::set<std::size_t> deg;
      for (const auto& c : r.set.curves) {
        deg.insert(c.degree());
        if (!c.is_polynomial()) ++row.rational_out;
      }
      row.degrees.assign(deg.begin(), deg.end());
      write_file_atomically(out_path, curves_to_json(r.set));
      row.status = "ok";
    }
  } catch (const InputError& e) {
    reject(e.what());
  } catch (const IoError& e) {
    reject(e.what());
  } catch (const std::bad_alloc&) {
    reject(svg + ": out of memory");
    row.reason_class = "oom";
  } catch (const std::exception& e) {
    reject(svg + ": internal error: " + e.what());
    row.reason_class = "internal error";
  }
  row.ms = ms_since(t0);
  return row;
}

ClipartSummary convert_clipart(const ClipartOptions& opt) {
  const auto t0 = Clock::now();
  std::vector<std::string> files = list_svg_files(opt.source_dir);
  if (opt.limit && files.size() > opt.limit) files.resize(opt.limit);
  const std::vector<std::string> names = instance_names(files);
  const fs::path out(opt.out_dir), rows_dir = out / "rows", stage = out / "staged";
  fs::create_directories(rows_dir);
  fs::create_directories(stage);
  fs::create_directories(out / "poly");
  fs::create_directories(out / "rational");

  struct Running {
    std::size_t index;
    pid_t pid;
    Clock::time_point start;
  };
  std::vector<ClipartRow> rows(files.size());
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  // Start order: by FNV-1a of the path relative to the source (ClipartOptions::time_budget_s).
  std::vector<std::size_t> order(files.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  {
    std::vector<std::uint64_t> key(files.size());
    for (std::size_t i = 0; i < files.size(); ++i)
      key[i] = fnv1a(fs::path(files[i]).lexically_relative(opt.source_dir).string());
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  }
  std::vector<bool> started(files.size(), false);
  const int jobs = std::max(1, opt.jobs);
  std::fflush(nullptr);
  auto finish = [&](const Running& r, int status, bool timed_out, const rusage& ru) {
    const double wall = ms_since(r.start);
    const double cpu = 1e3 * (double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                              1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec));
    const fs::path rp = rows_dir / (names[r.index] + ".json");
    ClipartRow row;
    bool have = false;
    if (!timed_out && WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(rp)) {
      try {
        row = row_from_json(json::parse(read_file(rp.string())));
        have = true;
      } catch (...) {
      }
    }
    if (!have) {
      row.source = files[r.index];
      row.status = "rejected";
      if (timed_out) {
        row.reason_class = "timeout";
        row.reason = files[r.index] + ": import + clean-up took more than " + std::to_string(int(opt.timeout_s)) +
                     " s (killed)";
      } else if (WIFSIGNALED(status)) {
        // RLIMIT_AS makes GMP abort (SIGABRT) or new throw; both are out of memory.
        row.reason_class = WTERMSIG(status) == SIGABRT ? "oom or abort" : "crash";
        row.reason = files[r.index] + ": the converting process died of signal " + std::to_string(WTERMSIG(status));
      } else {
        row.reason_class = WIFEXITED(status) && WEXITSTATUS(status) == 86 ? "oom" : "crash";
        row.reason = files[r.index] + ": the converting process exited with code " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
      }
    }
    row.wall_ms = wall;
    row.cpu_ms = cpu;
    fs::remove(rp);
    rows[r.index] = std::move(row);
    ++done;
  };
  auto last_progress = Clock::now();
  while (done < files.size()) {
    if (opt.time_budget_s > 0 && next < files.size() && ms_since(t0) > opt.time_budget_s * 1000) {
      // The budget is spent: the files not started are rows of their own.
      for (; next < files.size(); ++next) {
        ClipartRow& r = rows[order[next]];
        r.source = files[order[next]];
        r.status = "not_started";
        r.reason_class = "time budget";
        r.reason = "not started: the --time-budget of " + std::to_string(int(opt.time_budget_s)) + " s was spent";
        ++done;
      }
    }
    while (int(running.size()) < jobs && next < files.size()) {
      const std::size_t i = order[next++];
      const pid_t pid = ::fork();
      if (pid < 0) throw IoError("fork failed");
      if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (opt.memory_bytes) {
          rlimit rl{opt.memory_bytes, opt.memory_bytes};
          ::setrlimit(RLIMIT_AS, &rl);
        }
        rlimit core{0, 0};
        ::setrlimit(RLIMIT_CORE, &core);
        int code = 0;
        try {
          ClipartRow row = convert_clipart_file(files[i], (stage / (names[i] + ".json")).string(), opt.arcs,
                                                opt.coordinates);
          if (row.status == "ok") row.file = names[i] + ".json";
          write_file_atomically((rows_dir / (names[i] + ".json")).string(), row_json(row).dump() + "\n");
        } catch (const std::bad_alloc&) {
          code = 86;
        } catch (...) {
          code = 6;
        }
        std::fflush(nullptr);
        ::_exit(code);
      }
      running.push_back({i, pid, Clock::now()});
    }
    bool progressed = false;
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      rusage ru{};
      const pid_t w = ::wait4(running[k].pid, &status, WNOHANG, &ru);
      if (w == running[k].pid) {
        finish(running[k], status, false, ru);
        running.erase(running.begin() + std::ptrdiff_t(k));
        progressed = true;
        continue;
      }
      if (ms_since(running[k].start) > opt.timeout_s * 1000) {
        ::kill(running[k].pid, SIGKILL);
        ::wait4(running[k].pid, &status, 0, &ru);
        finish(running[k], status, true, ru);
        running.erase(running.begin() + std::ptrdiff_t(k));
        progressed = true;
        continue;
      }
      ++k;
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (opt.progress && (done == files.size() || ms_since(last_progress) > 2000)) {
      last_progress = Clock::now();
      std::fprintf(stderr, "\rbguard gen clipart: %zu / %zu files, %.0f s", done, files.size(), ms_since(t0) / 1000);
      if (done == files.size()) std::fputc('\n', stderr);
    }
  }

  // Instances: polynomial ones to poly/, the others (rational arcs) to rational/.
  ClipartSummary s;
  s.files = files.size();
  json all = json::array(), poly = json::array(), rat = json::array();
  std::vector<double> ms, cpu;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ClipartRow& r = rows[i];
    s.curves_in += r.curves_in;
    for (const auto& [k, n] : r.notes) s.notes_by_kind[k] += n;
    for (const auto& [k, n] : r.changes) s.changes_by_kind[k] += n;
    if (r.status != "not_started") ms.push_back(r.ms > 0 ? r.ms : r.wall_ms);  // killed or crashed: the driver's clock
    if (r.status != "not_started") cpu.push_back(r.cpu_ms);
    if (r.status == "ok") {
      ++s.ok;
      s.curves_out += r.curves_out;
      const bool rational = r.rational_out > 0;
      const std::string sub = rational ? "rational" : "poly";
      fs::rename(stage / r.file, out / sub / r.file);
      r.file = sub + "/" + r.file;
      (rational ? s.rational : s.polynomial) += 1;
      json e = {{"file", fs::path(r.file).filename().string()}, {"source", r.source}, {"curves", r.curves_out},
                {"degrees", r.degrees}, {"rational", rational}, {"domain", "closed"}};
      if (r.approximated_arcs) {
        // Polynomial only because its arcs were approximated (within the clean-up's tolerance).
        e["approximated_arcs"] = r.approximated_arcs;
        ++s.approximated_instances;
        s.approximated_arcs += r.approximated_arcs;
      }
      (rational ? rat : poly).push_back(std::move(e));
    } else if (r.status == "not_started") {
      ++s.not_started;
    } else {
      ++s.rejected;
      ++s.rejected_by_reason[r.reason_class];
    }
    all.push_back(row_json(r));
  }
  s.median_ms = quantile(ms, 0.5);
  s.p99_ms = quantile(ms, 0.99);
  s.max_ms = ms.empty() ? 0 : *std::max_element(ms.begin(), ms.end());
  s.total_s = ms_since(t0) / 1000;
  s.cpu_median_ms = quantile(cpu, 0.5);
  s.cpu_p99_ms = quantile(cpu, 0.99);
  s.cpu_max_ms = cpu.empty() ? 0 : *std::max_element(cpu.begin(), cpu.end());
  for (double c : cpu) s.cpu_total_s += c / 1000;
  fs::remove_all(rows_dir);
  fs::remove_all(stage);

  auto sub_manifest = [&](const char* sub, const char* dataset, const json& inst, const char* what) {
    json m;
    m["format"] = "bguard-dataset-manifest";
    m["version"] = 1;
    m["dataset"] = dataset;
    m["description"] = what;
    m["paper"] = "BG Sec. 5.3 (clipart), RBG Sec. 5";
    m["generator"] = "bguard gen clipart";
    m["source"] = opt.source_dir;
    m["proof"] = "every instance passes BG Sec. 3.1 (a), (b), (c), checked exactly after the clean-up";
    std::size_t curves = 0;
    for (const auto& e : inst) curves += e["curves"].get<std::size_t>();
    m["totals"] = {{"instances", inst.size()}, {"curves", curves}};
    m["instances"] = inst;
    write_file_atomically((out / sub / "manifest.json").string(), m.dump(1) + "\n");
  };
  sub_manifest("poly", "clipart-poly", poly,
               opt.arcs == clean::RationalMode::keep
                   ? "openclipart files, cleaned; every curve polynomial (BG Table 2, mu table)"
                   : "openclipart files, cleaned; every curve polynomial (BG Table 2, mu table); arcs approximated "
                     "by cubics within the clean-up's tolerance where an instance says approximated_arcs");
  sub_manifest("rational", "clipart-rational", rat,
               "openclipart files, cleaned; some curves rational (arcs kept rational: the RBG constructions)");
  json m;
  m["format"] = "bguard-clipart-manifest";
  m["version"] = 1;
  m["source"] = opt.source_dir;
  m["generator"] = "bguard gen clipart";
  m["limits"] = {{"timeout_s", opt.timeout_s}, {"memory_bytes", opt.memory_bytes}, {"jobs", jobs},
                 {"time_budget_s", opt.time_budget_s}, {"limit", opt.limit}};
  m["arcs"] = opt.arcs == clean::RationalMode::keep ? "keep" : "approximate";
  m["coordinates"] = opt.coordinates == clean::CoordinateMode::nearest_double ? "double" : "exact";
  m["summary"] = {{"files", s.files},
                  {"ok", s.ok},
                  {"rejected", s.rejected},
                  {"not_started", s.not_started},
                  {"polynomial", s.polynomial},
                  {"rational", s.rational},
                  {"approximated_instances", s.approximated_instances},
                  {"approximated_arcs", s.approximated_arcs},
                  {"curves_in", s.curves_in},
                  {"curves_out", s.curves_out},
                  {"rejected_by_reason", s.rejected_by_reason},
                  {"changes_by_kind", s.changes_by_kind},
                  {"notes_by_kind", s.notes_by_kind},
                  {"ms_per_file", {{"median", s.median_ms}, {"p99", s.p99_ms}, {"max", s.max_ms}}},
                  {"cpu_ms_per_file", {{"median", s.cpu_median_ms}, {"p99", s.cpu_p99_ms}, {"max", s.cpu_max_ms}}},
                  {"total_s", s.total_s},
                  {"cpu_total_s", s.cpu_total_s}};
  m["files"] = all;
  write_file_atomically((out / "manifest.json").string(), m.dump(1) + "\n");
  return s;
}

std::string clipart_summary_text(const ClipartSummary& s) {
  std::string t;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "files: %zu; converted and cleaned: %zu (%zu polynomial, %zu with rational arcs); rejected: %zu\n"
                "curves: %zu imported -> %zu after the clean-up\n",
                s.files, s.ok, s.polynomial, s.rational, s.rejected, s.curves_in, s.curves_out);
  t += buf;
  if (s.approximated_instances) {
    std::snprintf(buf, sizeof buf, "arcs approximated by cubics: %zu arcs in %zu polynomial instances\n",
                  s.approximated_arcs, s.approximated_instances);
    t += buf;
  }
  if (s.not_started) {
    std::snprintf(buf, sizeof buf, "not started (time budget spent): %zu files\n", s.not_started);
    t += buf;
  }
  t += "rejected by reason:\n";
  for (const auto& [k, n] : s.rejected_by_reason) t += "  " + std::to_string(n) + " x " + k + "\n";
  t += "clean-up changes by kind:\n";
  for (const auto& [k, n] : s.changes_by_kind) t += "  " + std::to_string(n) + " x " + k + "\n";
  t += "import notes by kind (not in the curves, or exact readings worth knowing):\n";
  for (const auto& [k, n] : s.notes_by_kind) t += "  " + std::to_string(n) + " x " + k + "\n";
  std::snprintf(buf, sizeof buf, "time per file (import + clean-up): median %.1f ms, p99 %.1f ms, max %.1f ms; total %.1f s\n",
                s.median_ms, s.p99_ms, s.max_ms, s.total_s);
  t += buf;
  std::snprintf(buf, sizeof buf, "CPU time per file (the converting process): median %.1f ms, p99 %.1f ms, max %.1f ms; total %.1f s\n",
                s.cpu_median_ms, s.cpu_p99_ms, s.cpu_max_ms, s.cpu_total_s);
  t += buf;
  return t;
}

}  // namespace bguard::gen
