// bguard export MESH.json --to msh|vtu|svg -o FILE [--curves INPUT.json] [--approximate]
//              [--vtk-cells bezier|lagrange] [--iso K] [--samples S] [--report REPORT.json]
// Exit codes (core/errors.hpp): 0 written; 2 usage; 3 invalid input, or a
// mesh the format cannot carry faithfully (rational to msh without
// --approximate, degree above 10 to msh); 5 I/O error. docs/cli.md, "bguard export".
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/mesh_io.hpp"
#include "io/export.hpp"

namespace bguard::cli {

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "bguard export: %s\n", why);
  std::fprintf(stderr,
               "usage: bguard export MESH.json --to msh|vtu|svg -o FILE [--curves INPUT.json]\n"
               "       [--approximate] [--vtk-cells bezier|lagrange] [--iso K] [--samples S] [--report REPORT.json]\n"
               "  msh: gmsh MSH 4.1 Lagrange triangles and lines (nodes: the Bezier map at gmsh's nodes),\n"
               "       physical groups per curve and role; rational meshes need --approximate\n"
               "  vtu: VTK Bezier triangles (type 76) with HigherOrderDegrees and RationalWeights (exact map);\n"
               "       --vtk-cells lagrange: Lagrange cells (type 69) with the map's values, as msh\n"
               "  svg: picture of elements and curves; --iso K draws K-1 iso-lines per direction\n"
               "  --curves: the input curves (ids and roles name the groups; svg draws them)\n"
               "  --to may be left out when FILE ends in .msh, .vtu or .svg\n"
               "exit codes: 0 written, 2 usage, 3 invalid input or not representable in the format, 5 I/O error\n");
  return kExitUsage;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::string x(suffix);
  return s.size() >= x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
}

}  // namespace

int run_export(int argc, char** argv) {
  std::string mesh_path, out_path, to, curves_path, report_path;
  io::ExportOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    auto value = [&] { return next_value(argc, argv, i, v); };
    if (a == "-h" || a == "--help") {
      usage(nullptr);
      return kExitOk;
    } else if (a == "--to") {
      if (!value() || (v != "msh" && v != "vtu" && v != "svg")) return usage("--to needs msh, vtu or svg");
      to = v;
    } else if (a == "-o" || a == "--out") {
      if (!value()) return usage("-o needs a file");
      out_path = v;
    } else if (a == "--curves") {
      if (!value()) return usage("--curves needs a file");
      curves_path = v;
    } else if (a == "--report") {
      if (!value()) return usage("--report needs a file");
      report_path = v;
    } else if (a == "--approximate") {
      opt.approximate = true;
    } else if (a == "--vtk-cells") {
      if (!value() || (v != "bezier" && v != "lagrange")) return usage("--vtk-cells needs bezier or lagrange");
      opt.vtk_cells = v == "bezier" ? io::VtkCells::bezier : io::VtkCells::lagrange;
    } else if (a == "--iso") {
      const auto k = value() ? parse_count(v, 0, 64) : std::nullopt;
      if (!k) return usage("--iso needs an integer in [0, 64]");
      opt.iso = int(*k);
    } else if (a == "--samples") {
      const auto k = value() ? parse_count(v, 1, 4096) : std::nullopt;
      if (!k) return usage("--samples needs an integer in [1, 4096]");
      opt.samples = int(*k);
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (mesh_path.empty()) {
      mesh_path = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  if (mesh_path.empty()) return usage("missing MESH.json");
  if (out_path.empty()) return usage("missing -o FILE");
  if (to.empty()) {
    for (const char* f : {"msh", "vtu", "svg"})
      if (ends_with(out_path, (std::string(".") + f).c_str())) to = f;
    if (to.empty()) return usage("missing --to msh|vtu|svg (and FILE has no .msh, .vtu or .svg ending)");
  }
  if (opt.vtk_cells == io::VtkCells::lagrange && to != "vtu") return usage("--vtk-cells is for --to vtu");
  opt.source = mesh_path;

  Mesh<Rational> mesh;
  CurveSet curves;
  if (const auto code = exit_on_file_errors("bguard export", [&] {
        mesh = read_mesh(mesh_path);
        if (!curves_path.empty()) {
          curves = read_curves(curves_path);
          opt.curves = &curves;
        }
      }, "invalid input: "))
    return *code;
  const auto write = [&] {
    const io::ExportSummary sum = to == "msh"   ? io::export_msh(out_path, mesh, opt)
                                  : to == "vtu" ? io::export_vtu(out_path, mesh, opt)
                                                : io::export_svg(out_path, mesh, opt);
    if (!report_path.empty()) write_file_atomically(report_path, sum.to_json());
    std::fprintf(stderr, "bguard export %s -> %s: %s\n", mesh_path.c_str(), out_path.c_str(), sum.one_line().c_str());
    if (curves_path.empty() && to == "msh")
      std::fprintf(stderr, "bguard export: note: without --curves the physical groups are per curve only "
                           "(the mesh does not store roles or ids)\n");
  };
  return exit_on_file_errors("bguard export", write, "cannot export: ").value_or(kExitOk);
}

}  // namespace bguard::cli
