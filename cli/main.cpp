// bguard: one CLI for meshing, verifying, generating, benchmarking and reporting.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.hpp"
#include "core/errors.hpp"

namespace {

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: bguard <command> [options]\n"
               "commands:\n"
               "  mesh    INPUT.json -o MESH.json [--backend exact|float] [--mu 0.01]\n"
               "          [--domain auto|closed|bbox] [--stats STATS.json]\n"
               "  verify  MESH.json --curves INPUT.json [--report REPORT.json]\n"
               "  optimize MESH.json --curves INPUT.json -o OUT.json [--keep-straight] [--stats S.json]\n"
               "  gen     DATASET --count K --seed S --out DIR ...   (bguard gen --list)\n"
               "  bench   run|merge ...\n"
               "  report  RESULTS_DIR... --out REPORT_DIR\n"
               "  export  MESH.json --to msh|vtu|svg -o FILE [--curves INPUT.json] [--approximate]\n"
               "  import  svg FILE.svg | font FONT --glyph G   -o CURVES.json (SVG is also read directly)\n"
               "  clean   CURVES.json|FILE.svg -o CLEAN.json [--log LOG.json]   (certified clean-up)\n"
               "          [--rational keep|approximate]\n"
               "  history add RESULTS_DIR... --db HISTORY.sqlite   (list, upgrade)\n"
               "  dashboard --db HISTORY.sqlite --out SITE [--baseline COMMIT] [--fail-on-regression PCT]\n"
               "exit codes: 0 ok, 1 mesh invalid/undecided (verify), 2 usage, 3 invalid input,\n"
               "            4 meshing step failed, 5 I/O error, 6 internal error\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? bguard::kExitUsage : bguard::kExitOk;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "mesh") return bguard::cli::run_mesh(argc - 1, argv + 1);
    if (cmd == "verify") return bguard::cli::run_verify(argc - 1, argv + 1);
    if (cmd == "gen") return bguard::cli::run_gen(argc - 1, argv + 1);
    if (cmd == "bench") return bguard::cli::run_bench(argc - 1, argv + 1);
    if (cmd == "report") return bguard::cli::run_report(argc - 1, argv + 1);
    if (cmd == "export") return bguard::cli::run_export(argc - 1, argv + 1);
    if (cmd == "import") return bguard::cli::run_import(argc - 1, argv + 1);
    if (cmd == "clean") return bguard::cli::run_clean(argc - 1, argv + 1);
    if (cmd == "history") return bguard::cli::run_history(argc - 1, argv + 1);
    if (cmd == "dashboard") return bguard::cli::run_dashboard(argc - 1, argv + 1);
    if (cmd == "optimize") return bguard::cli::run_optimize(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bguard %s: internal error: %s\n", cmd.c_str(), e.what());
    return bguard::kExitInternal;
  }
  std::fprintf(stderr, "bguard: unknown command '%s'\n", cmd.c_str());
  usage(stderr);
  return bguard::kExitUsage;
}
