// bguard mesh INPUT.json -o MESH.json [--backend exact|float] [--mu 0.01]
//             [--construction auto|bg|rbg|rbg-conepair|rbg-visibility] [--o-point midpoint|p0|below-w|below-half-w]
//             [--domain auto|closed|bbox] [--stats STATS.json] [--no-input-check]
//             [--self-check auto|always|never] [--max-memory SIZE] [--step3 plain|cdt[:ANGLE[,SIZE]]]
#include <cstdio>
#include <chrono>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "backends/pipeline.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "backends/stats_json.hpp"
#include "core/curve_io.hpp"
#include "core/mesh_io.hpp"
#include "harness/driver.hpp"
#include "optimize/pipeline_stage.hpp"

namespace bguard::cli {

namespace {

int usage_error(const std::string& why) {
  std::fprintf(stderr,
               "bguard mesh: %s\n"
               "usage: bguard mesh INPUT.json -o MESH.json [--backend exact|float] [--mu 0.01]\n"
               "                  [--construction auto|bg|rbg|rbg-conepair|rbg-visibility]\n"
               "                  [--o-point midpoint|p0|below-w|below-half-w]\n"
               "                  [--domain auto|closed|bbox] [--stats STATS.json] [--no-input-check]\n"
               "                  [--self-check auto|always|never] [--max-memory SIZE] [--optimize SPEC]\n"
               "                  [--free-choices short|paper] [--step3 plain|cdt[:ANGLE[,SIZE]]]\n"
               "  --step3: step (3) as the plain constrained Delaunay triangulation (default), or\n"
               "                refined until every straight triangle has its smallest angle >= ANGLE\n"
               "                degrees (0 < ANGLE <= 30, default 20.7) and edges <= SIZE (default 0:\n"
               "                none), except where a guard edge blocks it (guard edges are never split)\n"
               "  --free-choices: exact backend: the guards, split points and bbox rectangle as short\n"
               "                dyadic points inside their valid regions (default), or the paper's formulas\n"
               "  --optimize: the optimisation stage after step (5) (bguard optimize; SPEC: default,\n"
               "                or target=L|adaptive=LMIN:LMAX,remesh=R,iterations=K,keep-straight)\n"
               "  --max-memory: resident-memory budget, e.g. 4G or 512M (default: 3/4 of the\n"
               "                machine's memory); exceeding it fails the running step (exit 4)\n"
               "  --construction: auto (default) is bg for polynomial input and rbg when any\n"
               "                curve is rational; --o-point: the point o of RBG Def. 5 (Fig. 7)\n",
               why.c_str());
  return kExitUsage;
}

template <class FT>
int finish(const PipelineResult<FT>& r, const std::string& input, const std::string& out, const std::string& stats_path,
           const Variant& variant, double ms_read) {
  const int code = r.ok ? kExitOk : (r.failed_step == Step::input ? kExitInvalidInput : kExitStepFailed);
  const std::string& backend = variant.backend;
  const std::string& mu_text = variant.mu;
  const Variant used{r.construction, variant.backend, variant.mu, variant.o_point, variant.step3};
  std::string meta = "{\"variant\": \"" + used.name() + "\", \"construction\": \"" + to_string(r.construction) +
                     "\", \"backend\": \"" + backend + "\", \"mu\": \"" + mu_text + "\", \"input\": " +
                     nlohmann::json(input).dump() + "}";
  double ms_write = 0;
  if (r.ok) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      write_mesh(out, r.mesh, meta);
    } catch (const IoError& e) {
      std::fprintf(stderr, "bguard mesh: %s\n", e.what());
      return kExitIo;
    }
    ms_write = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  if (!stats_path.empty()) {
    try {
      write_file_atomically(stats_path, mesh_stats_json(r.ok, r.failed_step, r.reason, r.domain, r.stats, variant,
                                                        r.construction, input, ms_read, ms_write));
    } catch (const IoError& e) {
      std::fprintf(stderr, "bguard mesh: %s\n", e.what());
      return kExitIo;
    }
  }
  if (r.ok) {
    std::printf("bguard mesh: %s -> %s (%s, mu %s, %s domain): %zu curved + %zu straight elements, degree %d%s, "
                "%zu + %zu bisections, %.1f ms\n",
                input.c_str(), out.c_str(), used.name().c_str(), mu_text.c_str(), to_string(r.domain),
                r.stats.curved_elements, r.stats.straight_elements, r.mesh.degree,
                r.mesh.weights.empty() ? "" : " rational", r.stats.count("step1", "bisections"),
                r.stats.count("step2", "bisections"), r.stats.ms_total);
  } else {
    std::fprintf(stderr, "bguard mesh: %s: failed in %s: %s\n", input.c_str(), step_name(r.failed_step),
                 r.reason.c_str());
  }
  return code;
}

}  // namespace

int run_mesh(int argc, char** argv) {
  std::string input, out, stats, backend = "exact", mu_text = "0.01", domain = "auto", self_check = "auto", max_memory, free_choices = "short", step3 = "plain";
  std::string construction = "auto", o_point = "midpoint", optimize;
  bool check = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) { return next_value(argc, argv, i, dst); };
    if (a == "-o" || a == "--output") { if (!value(out)) return usage_error("-o needs a path"); }
    else if (a == "--backend") { if (!value(backend)) return usage_error("--backend needs a name"); }
    else if (a == "--mu") { if (!value(mu_text)) return usage_error("--mu needs a number"); }
    else if (a == "--construction") { if (!value(construction)) return usage_error("--construction needs a name"); }
    else if (a == "--o-point") { if (!value(o_point)) return usage_error("--o-point needs midpoint|p0|below-w|below-half-w"); }
    else if (a == "--domain") { if (!value(domain)) return usage_error("--domain needs auto|closed|bbox"); }
    else if (a == "--stats") { if (!value(stats)) return usage_error("--stats needs a path"); }
    else if (a == "--no-input-check") check = false;
    else if (a == "--optimize") { if (!value(optimize)) return usage_error("--optimize needs a spec (default, or target=L|adaptive=LMIN:LMAX,remesh=R,iterations=K,keep-straight)"); }
    else if (a == "--max-memory") { if (!value(max_memory)) return usage_error("--max-memory needs a size (e.g. 4G)"); }
    else if (a == "--self-check") { if (!value(self_check)) return usage_error("--self-check needs auto|always|never"); }
    else if (a == "--step3") { if (!value(step3)) return usage_error("--step3 needs plain or cdt[:ANGLE[,SIZE]]"); }
    else if (a == "--free-choices") { if (!value(free_choices)) return usage_error("--free-choices needs short|paper"); }
    else if (a == "-h" || a == "--help") return usage_error("help"), kExitOk;
    else if (!a.empty() && a[0] == '-') return usage_error("unknown option " + a);
    else if (input.empty()) input = a;
    else return usage_error("more than one input file");
  }
  if (input.empty()) return usage_error("no input file");
  if (out.empty()) return usage_error("no output file (-o MESH.json)");
  PipelineOptions opt;
  const auto mu = parse_decimal(mu_text);
  if (!mu || *mu <= 0) return usage_error("--mu must be a positive number, got '" + mu_text + "'");
  opt.mu = *mu;
  const auto mode = parse_domain_mode(domain);
  if (!mode) return usage_error("--domain must be auto, closed or bbox");
  opt.domain = *mode;
  opt.check_input = check;
  if (!max_memory.empty()) {
    const auto m = harness::parse_memory(max_memory);
    if (!m || *m == 0) return usage_error("--max-memory must be a size such as 4G or 512M (a plain number is MiB), got '" + max_memory + "'");
    opt.max_memory = std::size_t(*m);
  }
  if (self_check == "auto") opt.self_check = SelfCheck::automatic;
  else if (self_check == "always") opt.self_check = SelfCheck::always;
  else if (self_check == "never") opt.self_check = SelfCheck::never;
  else return usage_error("--self-check must be auto, always or never");
  if (free_choices == "short") opt.short_choices = true;
  else if (free_choices == "paper") opt.short_choices = false;
  else return usage_error("--free-choices must be short or paper, got '" + free_choices + "'");
  if (!with_backend(backend, [](auto) {})) return usage_error("unknown backend '" + backend + "' (" + backend_names() + ")");
  const auto cons = parse_construction(construction);
  if (!cons) return usage_error("unknown construction '" + construction + "' (auto, " + construction_list() + ")");
  const auto op = parse_o_point(o_point);
  if (!op) return usage_error("unknown --o-point '" + o_point + "' (" + o_point_list() + ")");
  opt.construction = *cons;
  opt.o_point = *op;
  std::string step3_why;
  const auto s3 = parse_step3(step3, &step3_why);
  if (!s3) return usage_error(step3_why);
  opt.step3 = *s3;
  const Variant variant{*cons, backend, mu_text, *op, *s3};
  bguard::opt::OptimizeOptions optimize_opt;
  if (!optimize.empty())
    if (const std::string why = bguard::opt::parse_stage_spec(optimize, optimize_opt); !why.empty()) return usage_error(why);

  const auto t0 = std::chrono::steady_clock::now();
  CurveSet set;
  try {
    set = read_curves(input);
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard mesh: %s\n", e.what());
    return kExitIo;
  } catch (const InputError& e) {
    std::fprintf(stderr, "bguard mesh: %s\n", e.what());
    if (!stats.empty()) {
      try {
        write_file_atomically(stats, mesh_stats_json(false, Step::input, e.what(), DomainMode::auto_detect,
                                                     PipelineStats{}, variant, resolve_construction(*cons, set),
                                                     input, 0, 0));
      } catch (const IoError&) {
      }
    }
    return kExitInvalidInput;
  }
  const double ms_read = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  int code = kExitInternal;
  with_backend(backend, [&](auto b) {
    auto res = run_pipeline<decltype(b)>(set, opt);
    if (!optimize.empty()) bguard::opt::run_optimize_stage(res, set, optimize_opt);
    code = finish(res, input, out, stats, variant, ms_read);
  });
  return code;
}

}  // namespace bguard::cli
