// bguard bench run --datasets DIR... [--constructions auto,bg,rbg,...] [--backends exact,float]
//                  [--o-points midpoint,p0,...] [--mu 1e-2,...]
//                  [--jobs N] [--timeout S] [--memory M] --out RESULTS_DIR
//                  [--shard K/N] [--save-meshes K] [--no-progress] [--step3 plain|cdt[:ANGLE[,SIZE]]]
// bguard bench merge --out RESULTS_DIR PART_DIR...
// bguard bench worker ...   (internal: one run, one JSON line on stdout)
// See harness/README.md for the results format.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "backends/pipeline.hpp"
#include "backends/variant.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/errors.hpp"
#include "core/rational.hpp"
#include "harness/driver.hpp"
#include "harness/merge.hpp"
#include "harness/results.hpp"
#include "harness/worker.hpp"
#include "optimize/pipeline_stage.hpp"

namespace bguard::cli {

namespace {

const char* kUsage =
    "usage: bguard bench run --datasets DIR... --out RESULTS_DIR [--constructions auto[,...]]\n"
    "                        [--backends exact,float] [--o-points midpoint[,...]] [--mu 1e-2[,...]]\n"
    "                        [--jobs N] [--timeout SECONDS] [--memory 4G] [--shard K/N]\n"
    "                        [--save-meshes K] [--no-progress] [--optimize SPEC]\n"
    "                        [--step3 plain|cdt[:ANGLE[,SIZE]]]\n"
    "       bguard bench merge --out RESULTS_DIR PART_DIR...\n"
    "Every (instance, variant) runs in its own worker process and is verified exactly; the\n"
    "variants are constructions x backends x o-points x mu (bg takes the midpoint o only).\n"
    "Rows go to RESULTS_DIR/runs.jsonl (rerun to resume), the header to RESULTS_DIR/context.json.\n"
    "Constructions: auto (bg for polynomial input, rbg for rational), bg, rbg, rbg-conepair,\n"
    "rbg-visibility. O-points (RBG Fig. 7): midpoint, p0, below-w, below-half-w.\n"
    "Defaults: constructions auto; backends exact,float; o-points midpoint; mu 1e-2; jobs 1;\n"
    "timeout 600 s; memory 4G per worker; save-meshes 1 (meshes of the first K instances per\n"
    "dataset, for the report's pictures). --optimize SPEC: the optimisation stage after step (5)\n"
    "in every run (SPEC: default, or target=L,iterations=K,keep-straight; docs/cli.md); use\n"
    "another RESULTS_DIR than for runs without it (the run keys do not include it).\n"
    "--step3 cdt[:ANGLE[,SIZE]]: step (3) refines the straight region (smallest angle >= ANGLE\n"
    "degrees, 0 < ANGLE <= 30, default 20.7; edges <= SIZE, default 0 = no size criterion);\n"
    "part of every variant's name and key (\"bg/float+step3=cdt:20.7,0\"); default plain.\n";


int usage_error(const std::string& why) {
  std::fprintf(stderr, "bguard bench: %s\n%s", why.c_str(), kUsage);
  return kExitUsage;
}

std::string self_exe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  buf[n] = 0;
  return buf;
}

/// Parses the list "a,b,c" with `parse` (a registry lookup of
/// backends/variant.hpp) into `out`; the first unknown name, if any.
template <class T, class Parse>
std::optional<std::string> parse_names(const std::string& list, Parse parse, std::vector<T>& out) {
  out.clear();
  for (const auto& item : harness::split_list(list)) {
    const std::optional<T> id = parse(item);
    if (!id) return item;
    out.push_back(*id);
  }
  return std::nullopt;
}

int run_cmd(int argc, char** argv, int full_argc, char** full_argv) {
  harness::DriverOptions opt;
  opt.memory_bytes = std::uint64_t(4) << 30;
  std::string shard = "1/1";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) { return next_value(argc, argv, i, dst); };
    std::string v;
    if (a == "--datasets" || a == "--dataset") {
      while (i + 1 < argc && argv[i + 1][0] != '-') opt.datasets.push_back(argv[++i]);
    } else if (a == "--constructions" || a == "--construction") {
      if (!value(v)) return usage_error("--constructions needs a list");
      if (const auto bad = parse_names(v, parse_construction, opt.constructions))
        return usage_error("unknown construction '" + *bad + "' (auto, " + construction_list() + ")");
    } else if (a == "--o-points" || a == "--o-point") {
      if (!value(v)) return usage_error("--o-points needs a list");
      if (const auto bad = parse_names(v, parse_o_point, opt.o_points))
        return usage_error("unknown o-point '" + *bad + "' (" + o_point_list() + ")");
    } else if (a == "--backends" || a == "--backend") {
      if (!value(v)) return usage_error("--backends needs a list");
      opt.backends = harness::split_list(v);
    } else if (a == "--mu") {
      if (!value(v)) return usage_error("--mu needs a list");
      opt.mus = harness::split_list(v);
    } else if (a == "--jobs" || a == "-j") {
      if (!value(v)) return usage_error("--jobs needs a number");
      opt.jobs = std::atoi(v.c_str());
      if (opt.jobs < 1) return usage_error("--jobs must be >= 1, got '" + v + "'");
    } else if (a == "--timeout") {
      if (!value(v)) return usage_error("--timeout needs seconds");
      char* end = nullptr;
      opt.timeout_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end || !(opt.timeout_s > 0)) return usage_error("--timeout must be > 0 seconds");
    } else if (a == "--memory") {
      if (!value(v)) return usage_error("--memory needs a size");
      const auto m = harness::parse_memory(v);
      if (!m) return usage_error("--memory must be a size like 4G, 512M or 0 (no limit), got '" + v + "'");
      opt.memory_bytes = *m;
    } else if (a == "--out" || a == "-o") {
      if (!value(opt.out)) return usage_error("--out needs a directory");
    } else if (a == "--shard") {
      if (!value(shard)) return usage_error("--shard needs K/N");
    } else if (a == "--save-meshes") {
      if (!value(v)) return usage_error("--save-meshes needs a count");
      opt.save_meshes = std::atoi(v.c_str());
    } else if (a == "--optimize") {
      if (!value(opt.optimize)) return usage_error("--optimize needs a spec (default, or target=L,iterations=K,keep-straight)");
      bguard::opt::OptimizeOptions oo;
      if (const std::string why = bguard::opt::parse_stage_spec(opt.optimize, oo); !why.empty()) return usage_error(why);
    } else if (a == "--step3") {
      if (!value(v)) return usage_error("--step3 needs plain or cdt[:ANGLE[,SIZE]]");
      std::string why;
      const auto s3 = parse_step3(v, &why);
      if (!s3) return usage_error(why);
      opt.step3 = *s3;
    } else if (a == "--no-progress") {
      opt.progress = false;
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else {
      return usage_error("unknown argument '" + a + "'");
    }
  }
  if (opt.datasets.empty()) return usage_error("no --datasets");
  if (opt.out.empty()) return usage_error("no --out RESULTS_DIR");
  if (opt.constructions.empty()) return usage_error("no constructions");
  if (opt.o_points.empty()) return usage_error("no o-points");
  if (opt.backends.empty()) return usage_error("no backends");
  for (const auto& b : opt.backends)
    if (!with_backend(b, [](auto) {})) return usage_error("unknown backend '" + b + "' (" + backend_names() + ")");
  if (opt.mus.empty()) return usage_error("no mu");
  for (const auto& m : opt.mus) {
    const auto q = parse_decimal(m);
    if (!q || *q <= 0) return usage_error("mu must be positive numbers, got '" + m + "'");
  }
  const auto s = harness::parse_shard(shard);
  if (!s) return usage_error("--shard must be K/N with 1 <= K <= N, got '" + shard + "'");
  opt.shard = *s;
  opt.exe = self_exe();
  if (opt.exe.empty()) return usage_error("cannot find the bguard executable (/proc/self/exe)");
  return harness::run_driver(opt, harness::make_context(full_argc, full_argv));
}

int merge_cmd(int argc, char** argv, int full_argc, char** full_argv) {
  std::string out;
  std::vector<std::string> parts;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" || a == "-o") {
      if (!next_value(argc, argv, i, out)) return usage_error("--out needs a directory");
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else {
      parts.push_back(a);
    }
  }
  if (out.empty()) return usage_error("merge: no --out RESULTS_DIR");
  if (parts.empty()) return usage_error("merge: no part directories");
  return harness::merge_results(out, parts, harness::make_context(full_argc, full_argv));
}

int worker_cmd(int argc, char** argv) {
  harness::WorkerRequest req;
  bool have_backend = false, have_mu = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--dataset") req.dataset = v;
    else if (a == "--instance") req.instance = v;
    else if (a == "--file") req.file = v;
    else if (a == "--construction") {
      const auto c = parse_construction(v);
      if (!c) return usage_error("worker: unknown construction '" + v + "' (auto, " + construction_list() + ")");
      req.variant.construction = *c;
    } else if (a == "--o-point") {
      const auto o = parse_o_point(v);
      if (!o) return usage_error("worker: unknown o-point '" + v + "' (" + o_point_list() + ")");
      req.variant.o_point = *o;
    } else if (a == "--backend") {
      req.variant.backend = v;
      have_backend = true;
    } else if (a == "--mu") {
      req.variant.mu = v;
      have_mu = true;
    }
    else if (a == "--mesh-out") req.mesh_out = v;
    else if (a == "--optimize") req.optimize = v;
    else if (a == "--step3") {
      std::string why;
      const auto s3 = parse_step3(v, &why);
      if (!s3) return usage_error("worker: " + why);
      req.variant.step3 = *s3;
    }
    else return usage_error("worker: unknown argument '" + a + "'");
  }
  if (req.file.empty() || !have_backend || !have_mu || req.variant.backend.empty() || req.variant.mu.empty())
    return usage_error("worker: needs --file --backend --mu");
  try {
    const auto row = harness::run_one(req);
    std::printf("%s\n", row.dump().c_str());
    std::fflush(stdout);
  } catch (const std::bad_alloc&) {
    // Under RLIMIT_AS: report through the exit code (the heap is unusable).
    static const char msg[] = "bguard bench worker: out of memory (std::bad_alloc)\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(harness::kWorkerOutOfMemory);
  }
  return kExitOk;
}

}  // namespace

int run_bench(int argc, char** argv) {
  if (argc < 2) return usage_error("missing subcommand (run, merge)");
  const std::string sub = argv[1];
  // The context header records the whole command line ("bguard bench ...").
  std::vector<char*> full;
  static char prog[] = "bguard";
  full.push_back(prog);
  for (int i = 0; i < argc; ++i) full.push_back(argv[i]);
  if (sub == "run") return run_cmd(argc - 1, argv + 1, int(full.size()), full.data());
  if (sub == "merge") return merge_cmd(argc - 1, argv + 1, int(full.size()), full.data());
  if (sub == "worker") return worker_cmd(argc - 1, argv + 1);
  if (sub == "-h" || sub == "--help") {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  return usage_error("unknown subcommand '" + sub + "' (run, merge)");
}

}  // namespace bguard::cli
