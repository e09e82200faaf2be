// Issue 3 performance targets, single-threaded:
//   10,000-element cubic mesh verified exactly in <= 2 s;
//   1,000-element degree-10 mesh in <= 5 s.
// The meshes are synthetic curved grids (verify/synthetic_mesh.hpp) with
// double coordinates, as written by the float backend / double output.
#include <benchmark/benchmark.h>

#include "verify/synthetic_mesh.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::verify;

namespace {

void run(benchmark::State& state, int rows, int cols, int n, bool quality, bool round_to_double) {
  const Mesh<Rational> m = synthetic_grid_mesh(rows, cols, n, Rational(1, 2), round_to_double);
  CurveSet curves;
  curves.domain = DomainMode::bbox;
  VerifyOptions opt;
  opt.quality = quality;
  VerifyReport rep;
  for (auto _ : state) {
    rep = verify_mesh(m, curves, opt);
    benchmark::DoNotOptimize(rep);
  }
  if (!rep.certified()) state.SkipWithError("benchmark mesh not certified");
  state.counters["elements"] = double(m.triangles.size());
  state.counters["exact_fallbacks"] = double(rep.jacobian.exact_fallbacks);
}

}  // namespace

BENCHMARK_CAPTURE(run, cubic_10000_double, 50, 100, 3, false, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, cubic_10000_double_with_quality, 50, 100, 3, true, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, cubic_10000_rational_coords, 50, 100, 3, false, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, degree10_1000_double, 20, 25, 10, false, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, degree10_1000_double_with_quality, 20, 25, 10, true, true)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
