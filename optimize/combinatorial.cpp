#include "optimize/combinatorial.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "optimize/collapse_edge.hpp"
#include "optimize/flip_edge.hpp"
#include "optimize/half_edge_mesh.hpp"
#include "optimize/newton_majorization.hpp"
#include "optimize/quadrature.hpp"
#include "optimize/split_edge.hpp"

namespace bguard::opt {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
/// Lattice weight of the sample points whose max is E_conf's max (the
/// weight does not change a max; the points are the objective's).
constexpr double kSampleLatticeWeight = 0.1;

/// Accumulates one remesh iteration's geometric phase. The objectives are
/// of different meshes in each phase, so they are not summed: "before" is
/// the first phase's start, "after" the last phase's end.
void add(GeometricStats& a, const GeometricStats& b, bool first) {
  if (first) a.objective_before = b.objective_before;
  a.objective_after = b.objective_after;
  a.frozen_elements += b.frozen_elements;
  a.iterations += b.iterations;
  a.rounds += b.rounds;
  a.accepted_steps += b.accepted_steps;
  a.rejected_irregular += b.rejected_irregular;
  a.rejected_other += b.rejected_other;
  a.ms += b.ms;
  a.certify.calls += b.certify.calls;
  a.certify.refused += b.certify.refused;
  a.certify.filter_decided += b.certify.filter_decided;
  a.certify.exact_decided += b.certify.exact_decided;
  a.reverted |= b.reverted;
  a.termination = b.termination;
}
}  // namespace

RemeshResult remesh(const Mesh<Rational>& input, const CurveSet& curves, const RemeshOptions& opt) {
  RemeshResult r;
  RemeshStats& st = r.stats;
  const BasisTable basis = basis_table(input.degree, energy_rule(input.degree, kSampleLatticeWeight));
  Mesh<Rational> mesh = input;
  std::vector<double> targets = initial_targets(opt.sizing, mesh.vertices.size());
  {
    const std::vector<double> e = element_max_econf(mesh, basis);
    st.e_limit_start = e.empty() ? 0 : *std::max_element(e.begin(), e.end());
  }
  const ModelOptions mo{opt.keep_straight, opt.doubles};
  for (int it = 0; it < opt.iterations; ++it) {
    RemeshIteration ri;
    // E_limit (App. C.2) starts at the initial max E_conf and is halved per
    // iteration; Sec. 4.3 names it "the above dynamic threshold", i.e.
    // E_thres, which App. C.3 clamps at 4. Unclamped it fell below 2 (the
    // minimum of E_conf) after ~11 iterations on a B instance, every collapse
    // and flip was then refused and splits alone took the mesh from 246 to
    // 2,223 elements in 20 iterations.
    const double e_limit = threshold(st.e_limit_start, it);
    ri.e_limit = e_limit;
    ri.e_thres = e_limit;
    auto t0 = Clock::now();
    try {
      const MeshModel model(mesh, curves, mo);
      HalfEdgeMesh h = build_half_edge_mesh(model, mesh, targets);
      OperatorContext ctx;
      ctx.basis = &basis;
      ctx.e_limit = e_limit;
      ctx.certify = &st.certify;
      ri.split = split_long_edges(h, ctx);
      ri.collapse = collapse_short_edges(h, ctx);
      ri.flip = flip_edges(h, ctx);
      targets.clear();
      mesh = to_mesh(h, &targets);
    } catch (const ModelError& e) {
      r.reason = std::string("combinatorial optimisation: ") + e.what();
      return r;
    }
    ri.ms_combinatorial = ms_since(t0);
    t0 = Clock::now();
    if (opt.geometric.iterations > 0) {
      try {
        MeshModel model(mesh, curves, mo);
        GeometricOptions go = opt.geometric;  // the stats keep the first start and the last end (add())
        go.objective_before = it == 0;
        go.objective_after = it + 1 == opt.iterations;
        const GeometricStats g = opt.newton ? optimize_geometry_newton(model, go) : optimize_geometry_ceres(model, go);
        add(st.geometric, g, it == 0);
        if (g.reverted) {
          r.reason = "geometric optimisation: the final state failed re-certification (reverted)";
          return r;
        }
        mesh = model.to_mesh(model.current());
      } catch (const ModelError& e) {
        r.reason = std::string("combinatorial optimisation produced a mesh the model refuses: ") + e.what();
        return r;
      }
    }
    ri.ms_geometric = ms_since(t0);
    update_targets(opt.sizing, mesh, element_max_econf(mesh, basis), ri.e_thres, targets);
    ri.elements = mesh.triangles.size();
    st.split += ri.split, st.collapse += ri.collapse, st.flip += ri.flip;
    st.ms_combinatorial += ri.ms_combinatorial, st.ms_geometric += ri.ms_geometric;
    if (opt.progress)
      std::fprintf(stderr,
                   "[optimize] iteration %d: %zu elements; split %zu (refused %zu irregular), collapse %zu "
                   "(refused %zu irregular, %zu E_limit), flip %zu (refused %zu irregular, %zu E_limit); "
                   "E_limit %.4g; %.0f + %.0f ms\n",
                   it + 1, ri.elements, ri.split.done, ri.split.refused_irregular, ri.collapse.done,
                   ri.collapse.refused_irregular, ri.collapse.refused_limit, ri.flip.done, ri.flip.refused_irregular,
                   ri.flip.refused_limit, ri.e_limit, ri.ms_combinatorial, ri.ms_geometric);
    st.iterations.push_back(ri);
  }
  r.mesh = std::move(mesh);
  r.ok = true;
  return r;
}

}  // namespace bguard::opt
