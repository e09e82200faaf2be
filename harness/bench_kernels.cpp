// Micro-benchmarks of the per-step kernels of BG Sec. 3.4 on both backends
// (issue 5, item 2): bisection (step 1), guard construction (Sec. 3.2, steps
// 1-2), the envelope test (step 2), control point construction (Sec. 3.3.1
// step 4, Sec. 3.3.2 step 5) and the det J bound (verifier, Sec. 5.2's
// "lower bound on the Jacobian determinant"). Inputs are fixed cubic curves
// with coordinates on a dyadic grid (exact doubles), so both backends start
// from identical numbers; the exact backend's numbers then grow as in a real
// run after a few bisections (the "depth" argument).
//
//   bench_kernels --benchmark_out=kernels.json --benchmark_out_format=json
// The JSON (with Google Benchmark's "context" block: host, CPUs, caches,
// build type) is read by reports/bguard_report.py --kernels.
#include <benchmark/benchmark.h>

#include <vector>

#include "backends/bisect_until_guardable.hpp"
#include "backends/construction_bg.hpp"
#include "backends/curved_element.hpp"
#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/piece.hpp"
#include "backends/straight_element.hpp"
#include "core/mesh.hpp"
#include "verify/jacobian_bound.hpp"

using namespace bguard;

namespace {

template <class B>
Vec2<typename B::FT> P(double x, double y) {
  return {B::from_rational(rational_from_double(x)), B::from_rational(rational_from_double(y))};
}

/// An S-shaped cubic that is not guardable as a whole (needs bisection).
template <class B>
Poly<typename B::FT> s_curve() {
  return {P<B>(0, 0), P<B>(1.25, 1.5), P<B>(1.75, -1.5), P<B>(3, 0)};
}

/// A tight U-turn cubic whose control vectors span more than pi: not
/// guardable until bisected (step 1, Prop. 3.2).
template <class B>
Poly<typename B::FT> u_curve() {
  return {P<B>(0, 0), P<B>(4, 3), P<B>(-4, 3), P<B>(0, 0.5)};
}

/// A guardable piece of the S-curve after `depth` bisections (left-most child),
/// with its initial width w_hat as step (1) sets it.
template <class B>
Piece<B> piece_at_depth(int depth) {
  Piece<B> p;
  p.c = s_curve<B>();
  p.w_hat = B::norm(p.c.front() - p.c.back());
  for (int d = 0; d < depth; ++d) p = bisect_piece(p).first;
  while (!curve_axis<B>(p.c)) p = bisect_piece(p).first;
  return p;
}

template <class B>
typename B::FT mu() {
  return B::from_rational(Rational(1, 100));
}

template <class B>
void BM_bisect_piece(benchmark::State& st) {
  const Piece<B> p = piece_at_depth<B>(int(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(bisect_piece(p));
}

template <class B>
void BM_bisect_until_guardable(benchmark::State& st) {
  Piece<B> root;
  root.c = u_curve<B>();
  root.w_hat = B::norm(root.c.front() - root.c.back());
  PipelineOptions opt;
  const ConstructionContext<B> ctx;
  std::size_t bis = 0;
  for (auto _ : st) {
    std::vector<Piece<B>> out;
    bis = 0;
    benchmark::DoNotOptimize(bisect_until_guardable<B, BgConstruction<B>>(root, ctx, opt, out, bis));
  }
  st.counters["bisections"] = double(bis);
}

template <class B>
void BM_make_guarded(benchmark::State& st) {
  const Piece<B> base = piece_at_depth<B>(int(st.range(0)));
  for (auto _ : st) {
    Piece<B> p = base;
    benchmark::DoNotOptimize(make_guarded(p, mu<B>()));
  }
}

template <class B>
void BM_envelope_test(benchmark::State& st) {
  // Two neighbouring pieces (shared endpoint) and two distant ones.
  Piece<B> root;
  root.c = u_curve<B>();
  root.w_hat = B::norm(root.c.front() - root.c.back());
  // Eight consecutive pieces (three rounds of bisection), as step (2) sees them.
  std::vector<Piece<B>> pieces{root};
  for (int round = 0; round < 3; ++round) {
    std::vector<Piece<B>> next;
    for (const auto& p : pieces) {
      auto [l, r] = bisect_piece(p);
      next.push_back(std::move(l));
      next.push_back(std::move(r));
    }
    pieces = std::move(next);
  }
  for (auto& p : pieces)
    if (!curve_axis<B>(p.c) || !make_guarded(p, mu<B>())) {
      st.SkipWithError("test piece not guardable");
      return;
    }
  if (pieces.size() < 3) {
    st.SkipWithError("test curve needs >= 3 pieces");
    return;
  }
  const bool shared = st.range(0) == 1;
  const auto& a = pieces.front().envelope;
  const auto& b = shared ? pieces[1].envelope : pieces.back().envelope;
  for (auto _ : st) benchmark::DoNotOptimize(envelopes_conflict<B>(a, b));
}

template <class B>
void BM_curved_element_net(benchmark::State& st) {
  Piece<B> p = piece_at_depth<B>(int(st.range(0)));
  make_guarded(p, mu<B>());
  std::vector<Vec2<typename B::FT>> net(triangle_point_count(int(p.c.size()) - 1));
  for (auto _ : st) benchmark::DoNotOptimize(curved_element_net<B>(p.c, p.left, net.data()));
}

template <class B>
void BM_straight_element(benchmark::State& st) {
  const int n = int(st.range(0));
  Piece<B> p = piece_at_depth<B>(4);
  make_guarded(p, mu<B>());
  const auto a = p.c.front(), b = p.c.back(), c = p.left.o;
  std::vector<Vec2<typename B::FT>> net(triangle_point_count(n));
  for (auto _ : st) {
    const auto e = linear_edge<B>(a, b, n);
    straight_element_interior<B>(a, b, c, n, net.data());
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(net.data());
  }
}

/// det J lower bound (verify/jacobian_bound.hpp) of the curved element built
/// by the backend, in exact arithmetic on its exact value; range(1) = 0 runs
/// the interval filter, 1 forces the exact path.
template <class B>
void BM_det_j_bound(benchmark::State& st) {
  Piece<B> p = piece_at_depth<B>(int(st.range(0)));
  make_guarded(p, mu<B>());
  const int n = int(p.c.size()) - 1;
  std::vector<Vec2<typename B::FT>> net(triangle_point_count(n));
  curved_element_net<B>(p.c, p.left, net.data());
  Mesh<typename B::FT> m;
  m.degree = n;
  m.vertices = {p.c.front(), p.c.back(), p.left.o};
  m.triangles = {{0, 1, 2}};
  m.control_points = net;
  m.curved = {1};
  const Mesh<Rational> e = exact_copy(m);
  verify::JacobianBoundOptions opt;
  opt.use_filter = st.range(1) == 0;
  verify::ElementBound r;
  for (auto _ : st) {
    r = verify::jacobian_bound(e, 0, opt);
    benchmark::DoNotOptimize(r);
  }
  if (r.status != verify::ElementStatus::certified_regular) st.SkipWithError("element not certified regular");
}

}  // namespace

// range(0): bisection depth of the piece (exact numbers grow with depth).
#define BG_KERNEL(fn) \
  BENCHMARK_TEMPLATE(fn, ExactBackend)->Arg(2)->Arg(10)->Arg(30); \
  BENCHMARK_TEMPLATE(fn, FloatBackend)->Arg(2)->Arg(10)->Arg(30)
BG_KERNEL(BM_bisect_piece);
BG_KERNEL(BM_make_guarded);
BG_KERNEL(BM_curved_element_net);
BENCHMARK_TEMPLATE(BM_bisect_until_guardable, ExactBackend);
BENCHMARK_TEMPLATE(BM_bisect_until_guardable, FloatBackend);
BENCHMARK_TEMPLATE(BM_envelope_test, ExactBackend)->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(BM_envelope_test, FloatBackend)->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(BM_straight_element, ExactBackend)->Arg(3)->Arg(10);
BENCHMARK_TEMPLATE(BM_straight_element, FloatBackend)->Arg(3)->Arg(10);
BENCHMARK_TEMPLATE(BM_det_j_bound, ExactBackend)->Args({2, 0})->Args({10, 0})->Args({10, 1})->Args({30, 1});
BENCHMARK_TEMPLATE(BM_det_j_bound, FloatBackend)->Args({2, 0})->Args({10, 0})->Args({10, 1})->Args({30, 1});

BENCHMARK_MAIN();
