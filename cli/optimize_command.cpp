// bguard optimize MESH.json --curves INPUT.json -o OUT.json [--target-length L | --adaptive LMIN,LMAX]
//                 [--iterations K] [--remesh-iterations R] [--keep-straight] [--stats STATS.json] [--progress]
// Mesh optimisation that keeps every certificate (issue 12, optimize/optimize.hpp).
// Exit codes (core/errors.hpp): 0 written; 2 usage (including a target length
// <= 0 or NaN); 3 invalid input (unreadable mesh or curves, a mesh that does
// not belong to the curves, is not certified regular, or has a degree that a
// curve does not fit); 4 the optimisation failed; 5 I/O; nothing is written
// unless the result is complete.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/mesh_io.hpp"
#include "optimize/optimize.hpp"

namespace bguard::cli {

namespace {

int usage(const std::string& why) {
  if (!why.empty()) std::fprintf(stderr, "bguard optimize: %s\n", why.c_str());
  std::fprintf(stderr,
               "usage: bguard optimize MESH.json --curves INPUT.json -o OUT.json\n"
               "       [--target-length L | --adaptive LMIN,LMAX] [--iterations K] [--remesh-iterations R]\n"
               "       [--keep-straight] [--stats STATS.json] [--progress] [--solver ceres|newton]\n"
               "  geometric optimisation of E_conf (BG 2020 App. C.1, Ceres or App. A's Newton; K solver\n"
               "  iterations per phase); with a sizing option also R iterations of split/collapse/flip\n"
               "  (App. C.2, default 8) toward the target length (App. C.3). Every element certified\n"
               "  regular, curve edges exact restrictions of the input curves\n"
               "exit codes: 0 written, 2 usage, 3 invalid input (mesh not of the curves, not\n"
               "            certified regular, degree mismatch), 4 optimisation failed, 5 I/O error\n");
  return kExitUsage;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

/// The file's "numbers" ("exact" or "double"): bguard writes it near the top.
std::string numbers_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  std::smatch m;
  static const std::regex re("\"numbers\"\\s*:\\s*\"([a-z]+)\"");
  return std::regex_search(head, m, re) ? m[1].str() : "exact";
}

}  // namespace

int run_optimize(int argc, char** argv) {
  std::string mesh_path, curves_path, out, stats_path;
  opt::OptimizeOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    auto value = [&] { return next_value(argc, argv, i, v); };
    if (a == "-h" || a == "--help") return usage(""), kExitOk;
    if (a == "--curves") {
      if (!value()) return usage("--curves needs a file");
      curves_path = v;
    } else if (a == "-o" || a == "--output") {
      if (!value()) return usage("-o needs a path");
      out = v;
    } else if (a == "--stats") {
      if (!value()) return usage("--stats needs a path");
      stats_path = v;
    } else if (a == "--target-length") {
      double L;
      if (!value() || !parse_number(v, L)) return usage("--target-length needs a number");
      o.target_length = L;
    } else if (a == "--adaptive") {
      double lo, hi;
      const std::size_t c = value() ? v.find(',') : std::string::npos;
      if (c == std::string::npos || !parse_number(v.substr(0, c), lo) || !parse_number(v.substr(c + 1), hi))
        return usage("--adaptive needs LMIN,LMAX");
      o.adaptive = std::make_pair(lo, hi);
    } else if (a == "--iterations") {
      double k;
      if (!value() || !parse_number(v, k) || !(k >= 0) || k != std::floor(k) || k > 1e6)
        return usage("--iterations needs a non-negative integer");
      o.iterations = int(k);
    } else if (a == "--remesh-iterations") {
      double k;
      if (!value() || !parse_number(v, k) || !(k >= 0) || k != std::floor(k) || k > 1e6)
        return usage("--remesh-iterations needs a non-negative integer");
      o.remesh_iterations = int(k);
    } else if (a == "--keep-straight") {
      o.keep_straight = true;
    } else if (a == "--solver") {
      if (!value() || (v != "ceres" && v != "newton")) return usage("--solver needs ceres or newton");
      o.newton = v == "newton";
    } else if (a == "--progress") {
      o.progress = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage("unknown option " + a);
    } else if (mesh_path.empty()) {
      mesh_path = a;
    } else {
      return usage("unexpected argument " + a);
    }
  }
  if (mesh_path.empty()) return usage("missing MESH.json");
  if (curves_path.empty()) return usage("missing --curves INPUT.json");
  if (out.empty()) return usage("missing -o OUT.json");
  if (const std::string why = opt::validate(o); !why.empty()) return usage(why);

  Mesh<Rational> mesh;
  CurveSet curves;
  if (const auto code = exit_on_file_errors("bguard optimize", [&] {
        mesh = read_mesh(mesh_path);
        curves = read_curves(curves_path);
      }, "invalid input: "))
    return *code;
  const bool doubles = numbers_of(mesh_path) == "double";
  const opt::OptimizeResult r = opt::optimize_mesh(mesh, curves, doubles, o);
  auto write_stats = [&]() -> bool {
    if (stats_path.empty()) return true;
    try {
      write_file_atomically(stats_path, opt::optimize_stats_json(r, o, mesh_path, curves_path));
    } catch (const IoError& e) {
      std::fprintf(stderr, "bguard optimize: %s\n", e.what());
      return false;
    }
    return true;
  };
  if (r.outcome != opt::OptimizeResult::Outcome::ok) {
    std::fprintf(stderr, "bguard optimize: %s: %s\n", mesh_path.c_str(), r.reason.c_str());
    write_stats();
    return r.outcome == opt::OptimizeResult::Outcome::invalid_input ? kExitInvalidInput : kExitStepFailed;
  }
  const nlohmann::json meta = {{"optimized_from", mesh_path}, {"input", curves_path},
                               {"optimizer", o.newton ? "newton-composite-majorization" : "ceres-levenberg-marquardt"},
                               {"keep_straight", o.keep_straight}};
  try {
    if (doubles) write_mesh(out, opt::to_double_mesh(r.mesh), meta.dump());
    else write_mesh(out, r.mesh, meta.dump());
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard optimize: %s\n", e.what());
    return kExitIo;
  }
  if (!write_stats()) return kExitIo;
  const auto& s = r.stats;
  std::printf("bguard optimize: %s -> %s: %zu elements, degree %d%s; min scaled Jacobian %.6g -> %.6g, "
              "E_conf mean %.6g -> %.6g, max %.6g -> %.6g; %d iterations (%d accepted, %d refused as irregular), "
              "%.1f ms\n",
              mesh_path.c_str(), out.c_str(), s.after.elements, r.mesh.degree, r.mesh.weights.empty() ? "" : " rational",
              s.before.sj_min, s.after.sj_min, s.before.econf_mean, s.after.econf_mean, s.before.econf_max,
              s.after.econf_max, s.geometric.iterations, s.geometric.accepted_steps, s.geometric.rejected_irregular,
              s.ms_total);
  if (s.remeshed)
    std::printf("  combinatorial: %zu iterations; split %zu done (%zu refused irregular), collapse %zu done "
                "(%zu refused irregular, %zu over E_limit), flip %zu done (%zu refused irregular, %zu over E_limit); "
                "%zu -> %zu elements; %.1f ms combinatorial, %.1f ms geometric\n",
                s.remesh.iterations.size(), s.remesh.split.done, s.remesh.split.refused_irregular, s.remesh.collapse.done,
                s.remesh.collapse.refused_irregular, s.remesh.collapse.refused_limit, s.remesh.flip.done,
                s.remesh.flip.refused_irregular, s.remesh.flip.refused_limit, s.before.elements, s.after.elements,
                s.ms_combinatorial, s.ms_geometric);
  return kExitOk;
}

}  // namespace bguard::cli
