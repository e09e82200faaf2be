// Issue 3 performance targets, single-threaded:
//   10,000-element cubic mesh verified exactly in <= 2 s;
//   1,000-element degree-10 mesh in <= 5 s.
// Rational quartic grids (weights 4/3 inside) exercise the rational filters.
// The meshes are synthetic curved grids (verify/synthetic_mesh.hpp) with
// double coordinates, as written by the float backend / double output.
#include <benchmark/benchmark.h>

#include "verify/synthetic_mesh.hpp"
#include "verify/verify_mesh.hpp"

using namespace bguard;
using namespace bguard::verify;

namespace {

/// `rational`: weights 1 on the edges and 4/3 on the interior control points
/// (not shared, so the mesh stays C0): the rational det J path (degree 3n-3).
void run(benchmark::State& state, int rows, int cols, int n, bool quality, bool round_to_double, bool rational = false) {
  Mesh<Rational> m = synthetic_grid_mesh(rows, cols, n, Rational(1, 2), round_to_double);
  if (rational) {
    const std::size_t per = m.points_per_triangle();
    m.weights.assign(m.control_points.size(), Rational(1));
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (int i = n - 1; i >= 1; --i)
        for (int j = n - i - 1; j >= 1; --j) m.weights[t * per + bernstein_index(n, i, j)] = Rational(4, 3);
  }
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
// Rational meshes (RBG: order n_max + 1, so quartic for cubic input).
BENCHMARK_CAPTURE(run, rational_quartic_1000_rational_coords, 20, 25, 4, false, false, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, rational_quartic_1000_double_with_quality, 20, 25, 4, true, true, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, degree10_1000_double_with_quality, 20, 25, 10, true, true)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
