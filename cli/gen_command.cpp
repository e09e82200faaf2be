// bguard gen DATASET --out DIR [--count K] [--seed S] [--degree n] [--curves N]
//                    [--rational] [--size W] [--jobs J] [--quiet]
// bguard gen --list
// bguard gen --stats DIR
// bguard gen clipart --source openclipart|DIR --out DIR [--jobs N] [--limit K] [--timeout S] [--memory BYTES]
//                   [--time-budget S] [--arcs keep|approximate] [--coordinates double|exact]
// bguard gen clipart-like --out DIR [--count N] [--seed S] [--curves N] [--jobs J]
// Exit codes (core/errors.hpp): 0 ok; 2 usage; 3 invalid manifest/instance
// (--stats); 5 I/O error; 6 internal error (a generator's budget ran out).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/errors.hpp"
#include "core/rational.hpp"
#include "datasets_gen/clipart.hpp"
#include "datasets_gen/datasets.hpp"

namespace bguard::cli {

namespace {
int usage(const char* why) {
  if (why) std::fprintf(stderr, "bguard gen: %s\n", why);
  std::fprintf(stderr,
               "usage: bguard gen DATASET --out DIR [--count K] [--seed S] [--degree n] [--curves N]\n"
               "                  [--rational] [--size W] [--jobs J] [--quiet]\n"
               "       bguard gen clipart --source openclipart|DIR --out DIR [--jobs N] [--limit K]\n"
               "                  [--timeout S] [--memory BYTES] [--time-budget S] [--arcs keep|approximate]\n"
               "                  [--coordinates double|exact]\n"
               "       bguard gen clipart-like --out DIR [--count N] [--seed S] [--curves N] [--jobs J]\n"
               "       bguard gen --list\n"
               "       bguard gen --stats DIR\n"
               "defaults: --count 1000 (random), 100 (sweeps; 10 for sweep-10000), --seed 1, --degree 3,\n"
               "          --size 1, --jobs 2; named figures take no --count/--degree/--curves/--rational\n"
               "exit codes: 0 ok, 2 usage, 3 invalid dataset files (--stats), 5 I/O error (clipart: also\n"
               "            openclipart-svg not installed), 6 internal error\n");
  return kExitUsage;
}

bool parse_u64(const char* s, unsigned long long* out) {
  const auto k = s ? parse_count(s, 0, ~0ULL) : std::nullopt;
  if (k) *out = *k;
  return k.has_value();
}
/// bguard gen clipart (datasets_gen/clipart.hpp): real clip art, converted and cleaned.
int run_gen_clipart(int argc, char** argv) {
  gen::ClipartOptions opt;
  std::string source;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    auto value = [&] { return next_value(argc, argv, i, v); };
    if (a == "--source") {
      if (!value()) return usage("--source needs openclipart or a directory");
      source = v;
    } else if (a == "--out" || a == "-o") {
      if (!value()) return usage("--out needs a directory");
      opt.out_dir = v;
    } else if (a == "--jobs") {
      const auto k = value() ? parse_count(v, 1, 64) : std::nullopt;
      if (!k) return usage("--jobs needs an integer in 1..64");
      opt.jobs = int(*k);
    } else if (a == "--limit") {
      const auto k = value() ? parse_count(v, 1, ~0ULL) : std::nullopt;
      if (!k) return usage("--limit needs a positive integer");
      opt.limit = std::size_t(*k);
    } else if (a == "--timeout") {
      const auto k = value() ? parse_count(v, 1, 86400) : std::nullopt;
      if (!k) return usage("--timeout needs seconds in 1..86400");
      opt.timeout_s = double(*k);
    } else if (a == "--memory") {
      const auto k = value() ? parse_count(v, 0, ~0ULL) : std::nullopt;
      if (!k) return usage("--memory needs bytes (0: no limit)");
      opt.memory_bytes = std::size_t(*k);
    } else if (a == "--time-budget") {
      const auto k = value() ? parse_count(v, 1, 10000000) : std::nullopt;
      if (!k) return usage("--time-budget needs seconds");
      opt.time_budget_s = double(*k);
    } else if (a == "--arcs") {
      if (!value() || (v != "keep" && v != "approximate")) return usage("--arcs needs keep or approximate");
      opt.arcs = v == "keep" ? clean::RationalMode::keep : clean::RationalMode::approximate;
    } else if (a == "--coordinates") {
      if (!value() || (v != "double" && v != "exact")) return usage("--coordinates needs double or exact");
      opt.coordinates = v == "double" ? clean::CoordinateMode::nearest_double : clean::CoordinateMode::exact;
    } else if (a == "--quiet") {
      opt.progress = false;
    } else {
      return usage(("unknown option for clipart: " + a).c_str());
    }
  }
  if (source.empty()) return usage("clipart needs --source openclipart (or a directory of SVG files)");
  if (opt.out_dir.empty()) return usage("missing --out DIR");
  if (source == "openclipart") {
    opt.source_dir = gen::openclipart_dir();
    if (opt.source_dir.empty()) {
      std::fprintf(stderr,
                   "bguard gen clipart: the Debian package openclipart-svg is not installed (dpkg -L openclipart-svg "
                   "lists no SVG file); install it with scripts/setup.sh --with-openclipart\n");
      return kExitIo;
    }
  } else {
    opt.source_dir = source;
  }
  try {
    const gen::ClipartSummary s = gen::convert_clipart(opt);
    std::printf("bguard gen clipart: %s -> %s\n%s", opt.source_dir.c_str(), opt.out_dir.c_str(),
                gen::clipart_summary_text(s).c_str());
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard gen clipart: %s\n", e.what());
    return kExitIo;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "bguard gen clipart: %s\n", e.what());
    return kExitIo;
  }
  return kExitOk;
}

/// bguard gen clipart-like (datasets_gen/clipart.hpp): ABCD instances with injected, recorded mess.
int run_gen_clipart_like(int argc, char** argv) {
  std::string out;
  unsigned long long count = 100, seed = 1, curves = 0, jobs = 2;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    auto value = [&] { return next_value(argc, argv, i, v); };
    auto num = [&](unsigned long long lo, unsigned long long hi, unsigned long long& dst) {
      const auto k = value() ? parse_count(v, lo, hi) : std::nullopt;
      if (k) dst = *k;
      return k.has_value();
    };
    if (a == "--out" || a == "-o") {
      if (!value()) return usage("--out needs a directory");
      out = v;
    } else if (a == "--count") {
      if (!num(1, 1000000, count)) return usage("--count needs a positive integer");
    } else if (a == "--seed") {
      if (!num(0, ~0ULL, seed)) return usage("--seed needs a non-negative integer");
    } else if (a == "--curves") {
      if (!num(8, 100000, curves)) return usage("--curves needs an integer >= 8 (room for three defects)");
    } else if (a == "--jobs") {
      if (!num(1, 64, jobs)) return usage("--jobs needs an integer in 1..64");
    } else if (a == "--quiet") {
    } else {
      return usage(("unknown option for clipart-like: " + a).c_str());
    }
  }
  if (out.empty()) return usage("missing --out DIR");
  try {
    const gen::WriteSummary s = gen::write_clipart_like(seed, std::size_t(count), std::size_t(curves), out, int(jobs));
    std::fprintf(stderr, "bguard gen clipart-like: %zu instances, %zu curves, defects recorded in %s/manifest.json; %.1f s\n",
                 s.instances, s.curves, out.c_str(), s.seconds);
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard gen clipart-like: %s\n", e.what());
    return kExitIo;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "bguard gen clipart-like: %s\n", e.what());
    return kExitIo;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bguard gen clipart-like: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

int run_gen(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "clipart-like") == 0) return run_gen_clipart_like(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "clipart") == 0) return run_gen_clipart(argc, argv);
  gen::GenParams p;
  std::string out, stats_dir;
  bool list = false, quiet = false, have_count = false;
  unsigned long long jobs = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string text;
    auto value = [&]() -> const char* { return next_value(argc, argv, i, text) ? text.c_str() : nullptr; };
    unsigned long long v = 0;
    if (a == "-h" || a == "--help") {
      usage(nullptr);
      return kExitOk;
    } else if (a == "--list") {
      list = true;
    } else if (a == "--stats") {
      const char* s = value();
      if (!s) return usage("--stats needs a directory");
      stats_dir = s;
    } else if (a == "--out" || a == "-o") {
      const char* s = value();
      if (!s) return usage("--out needs a directory");
      out = s;
    } else if (a == "--count") {
      if (!parse_u64(value(), &v) || v == 0) return usage("--count needs a positive integer");
      p.count = std::size_t(v);
      have_count = true;
    } else if (a == "--seed") {
      if (!parse_u64(value(), &v)) return usage("--seed needs a non-negative integer");
      p.seed = v;
    } else if (a == "--degree") {
      if (!parse_u64(value(), &v) || v == 0 || v > 20) return usage("--degree needs an integer in 1..20");
      p.degree = int(v);
    } else if (a == "--curves") {
      if (!parse_u64(value(), &v) || v == 0) return usage("--curves needs a positive integer");
      p.curves = std::size_t(v);
    } else if (a == "--rational") {
      p.rational = true;
    } else if (a == "--size") {
      const char* s = value();
      const auto q = s ? parse_decimal(s) : std::nullopt;
      if (!q || *q <= 0) return usage("--size needs a positive number (decimal or p/q)");
      p.size = *q;
    } else if (a == "--jobs") {
      if (!parse_u64(value(), &v) || v == 0 || v > 64) return usage("--jobs needs an integer in 1..64");
      jobs = v;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (p.dataset.empty()) {
      p.dataset = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  (void)have_count;
  if (list) {
    std::printf("%-16s %-18s %s\n", "name", "from", "description");
    for (const auto& d : gen::all_datasets()) std::printf("%-16s %-18s %s\n", d.name.c_str(), d.paper.c_str(), d.description.c_str());
    return kExitOk;
  }
  if (!stats_dir.empty()) {
    if (const auto code = exit_on_file_errors(
            "bguard gen", [&] { std::fputs(gen::dataset_stats(stats_dir).c_str(), stdout); }, "invalid dataset file: "))
      return *code;
    return kExitOk;
  }
  if (p.dataset.empty()) return usage("missing DATASET (bguard gen --list names them)");
  if (out.empty()) return usage("missing --out DIR");
  const std::string err = gen::validate(p);
  if (!err.empty()) return usage(err.c_str());
  try {
    auto progress = [&](const std::string& ds, std::size_t n, std::size_t k) {
      if (!quiet && (n == k || n % 100 == 0)) std::fprintf(stderr, "\rbguard gen %s: %zu / %zu", ds.c_str(), n, k);
      if (!quiet && n == k) std::fputc('\n', stderr);
    };
    const gen::WriteSummary s = gen::write_dataset(p, out, int(jobs), progress);
    std::fprintf(stderr, "bguard gen %s: %zu instances, %zu curves, all proven (BG Sec. 3.1); %zu rejected candidates; %.1f s -> %s\n",
                 p.dataset.c_str(), s.instances, s.curves, s.rejections, s.seconds, out.c_str());
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard gen: %s\n", e.what());
    return kExitIo;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "bguard gen: %s\n", e.what());
    return kExitIo;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bguard gen: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace bguard::cli
