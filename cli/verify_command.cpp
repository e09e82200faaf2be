// bguard verify MESH.json --curves INPUT.json [--report REPORT.json] [--conformance exact|rounded]
// bguard verify MESH.msh [--report REPORT.json]   (gmsh Lagrange triangles: cli/verify_msh.cpp)
// Exit codes (core/errors.hpp): 0 certified; 1 invalid or undecided; 2 usage;
// 3 invalid input file; 5 I/O error.
#include <cctype>
#include <cstdio>
#include <cstring>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/verify_msh.hpp"
#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/mesh_io.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::cli {

namespace {
int usage(const char* why) {
  if (why) std::fprintf(stderr, "bguard verify: %s\n", why);
  std::fprintf(stderr,
               "usage: bguard verify MESH.json --curves INPUT.json [--report REPORT.json]\n"
               "       [--conformance exact|rounded] [--domain auto|closed|bbox] [--max-subdivisions N] [--no-quality]\n"
               "       bguard verify MESH.msh [--report REPORT.json] [--max-subdivisions N] [--no-quality]\n"
               "  MESH.msh: gmsh MSH 4.1 / 2.2 ASCII Lagrange triangles (orders 1-10); one verdict per element\n"
               "            (regularity and shared edges only: the file carries no curves, so no --curves)\n"
               "  --domain: the mode the mesh must have (default: the curves file's; pass the\n"
               "            --domain given to bguard mesh when it overrode the file)\n"
               "  --conformance rounded: curve edges must be the nearest doubles of the input\n"
               "                         curve's restriction (float meshes) instead of exactly it\n"
               "exit codes: 0 certified, 1 invalid or undecided, 2 usage, 3 invalid input file, 5 I/O error\n");
  return kExitUsage;
}
}  // namespace

int run_verify(int argc, char** argv) {
  std::string mesh_path, curves_path, report_path;
  verify::VerifyOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    auto value = [&] { return next_value(argc, argv, i, v); };
    if (a == "-h" || a == "--help") {
      usage(nullptr);
      return kExitOk;
    } else if (a == "--curves") {
      if (!value()) return usage("--curves needs a file");
      curves_path = v;
    } else if (a == "--report") {
      if (!value()) return usage("--report needs a file");
      report_path = v;
    } else if (a == "--max-subdivisions") {
      const auto k = value() ? parse_count(v, 0, ~0ULL) : std::nullopt;
      if (!k) return usage("--max-subdivisions needs a non-negative integer");
      opt.jacobian.max_subdivisions = std::size_t(*k);
    } else if (a == "--conformance") {
      if (!value() || (v != "exact" && v != "rounded")) return usage("--conformance needs exact or rounded");
      opt.conformance = v == "exact" ? verify::ConformanceMode::exact : verify::ConformanceMode::rounded;
    } else if (a == "--domain") {
      const auto mode = value() ? parse_domain_mode(v) : std::nullopt;
      if (!mode) return usage("--domain needs auto, closed or bbox");
      opt.domain = *mode;
    } else if (a == "--no-quality") {
      opt.quality = false;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (mesh_path.empty()) {
      mesh_path = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  if (mesh_path.empty()) return usage("missing MESH.json");
  const bool msh = mesh_path.size() >= 4 && [&] {
    std::string ext = mesh_path.substr(mesh_path.size() - 4);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".msh";
  }();
  if (msh) {
    if (!curves_path.empty())
      return usage("--curves is not supported with an .msh mesh: the file does not say which curve an edge lies on");
    if (opt.conformance != verify::ConformanceMode::exact || opt.domain != DomainMode::auto_detect)
      return usage("--conformance and --domain need --curves, which an .msh mesh does not support");
    return run_verify_msh(mesh_path, report_path, opt);
  }
  if (curves_path.empty()) return usage("missing --curves INPUT.json");
  Mesh<Rational> mesh;
  CurveSet curves;
  if (const auto code = exit_on_file_errors("bguard verify", [&] {
        mesh = read_mesh(mesh_path);
        curves = read_curves(curves_path);
      }, "invalid input: "))
    return *code;
  const verify::VerifyReport rep = verify::verify_mesh(mesh, curves, opt);
  std::fprintf(stderr, "bguard verify %s: %s", mesh_path.c_str(), rep.summary().c_str());
  if (!report_path.empty()) {
    try {
      write_file_atomically(report_path, rep.to_json());
    } catch (const IoError& e) {
      std::fprintf(stderr, "bguard verify: %s\n", e.what());
      return kExitIo;
    }
  }
  return rep.certified() ? kExitOk : kExitInvalidMesh;
}

}  // namespace bguard::cli
