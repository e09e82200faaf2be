// Commands whose issues are still open answer with a clear message and the
// usage exit code instead of pretending to work. Each definition here is
// removed when its command's own *_command.cpp lands.
#include <cstdio>

#include "cli/commands.hpp"
#include "core/errors.hpp"

namespace bguard::cli {
namespace {
int not_built(const char* what) {
  std::fprintf(stderr, "bguard %s: not available in this build yet (see the open issue)\n", what);
  return kExitUsage;
}
}  // namespace
#ifndef BGUARD_HAVE_MESH_COMMAND
int run_mesh(int, char**) { return not_built("mesh"); }
#endif
#ifndef BGUARD_HAVE_VERIFY_COMMAND
int run_verify(int, char**) { return not_built("verify"); }
#endif
#ifndef BGUARD_HAVE_GEN_COMMAND
int run_gen(int, char**) { return not_built("gen"); }
#endif
#ifndef BGUARD_HAVE_BENCH_COMMAND
int run_bench(int, char**) { return not_built("bench"); }
#endif
#ifndef BGUARD_HAVE_REPORT_COMMAND
int run_report(int, char**) { return not_built("report"); }
#endif
}  // namespace bguard::cli
