#include "optimize/geometric_ceres.hpp"

#include <ceres/ceres.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>

#include "optimize/compressed_cost.hpp"
#include "optimize/element_energy.hpp"
#include "optimize/enclosure_net.hpp"
#include "optimize/quadrature.hpp"

namespace bguard::opt {

namespace {

/// Total weight of the lattice samples per element (the quadrature's is 1):
/// 0.1 gave the best sampled quality on C instances (10 and 100 curves; 0.03,
/// 0.3 and 1 were worse in min scaled Jacobian or max E_conf).
constexpr double kLatticeWeight = 0.1;
constexpr int kMaxRounds = 20;
/// Refusals of one element in a round (after the first accepted step) that
/// end the round and hold it fixed. Measured (C10, C8, C100; both backends):
/// 2 held elements too early on small meshes (max E_conf 28 -> 120 on C10),
/// 5 hardly helped C100 exact (objective 64,735 vs 57,256 with 3).
constexpr int kFreezeAfter = 3;

using Clock = std::chrono::steady_clock;

class Progress : public ceres::IterationCallback {
 public:
  Progress(GeometricStats& s, bool print) : s_(s), print_(print) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    // A candidate with an element that could not be certified regular failed
    // its cost evaluation (Ceres: an unsuccessful step); told apart from a
    // step without decrease by the certificate's refusal count.
    bool irregular = false;
    if (it.iteration > 0) {
      irregular = !it.step_is_successful && s_.certify.refused > refused_;
      if (it.step_is_successful) ++s_.accepted_steps;
      else if (irregular) ++s_.rejected_irregular;
      else ++s_.rejected_other;
    }
    refused_ = s_.certify.refused;
    radius = it.trust_region_radius;
    // An element refused twice in this solve: end it here (the state is the
    // last accepted one) so that the next round holds that element fixed.
    // Refusals while the radius is still adapting from its start (before the
    // first accepted step) do not count.
    // (Ceres reports iteration 0, the start, as successful: it is no step.)
    if (it.iteration > 0 && it.step_is_successful && round_start_pending) round_start = s_.certify.refused_triangles.size(), round_start_pending = false;
    if (irregular && !round_start_pending) {
      std::map<std::size_t, int> times;
      for (std::size_t i = round_start; i < s_.certify.refused_triangles.size(); ++i)
        if (++times[s_.certify.refused_triangles[i]] >= kFreezeAfter) {
          stopped_for_freeze = true;
          return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
        }
    }
    if (print_)
      std::fprintf(stderr, "  optimize: iteration %d: objective %.6g, %s, %.0f ms\n", it.iteration, 2 * it.cost,
                   it.iteration == 0 ? "start" : it.step_is_successful ? "accepted" : irregular ? "refused (irregular)" : "refused",
                   it.cumulative_time_in_seconds * 1e3);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  GeometricStats& s_;
  bool print_;
  std::size_t refused_ = 0;

 public:
  std::size_t round_start = 0;
  bool round_start_pending = true;  ///< no step accepted yet (in the whole solve)
  bool stopped_for_freeze = false;
  double radius = 1e4;  ///< the trust region radius at the last iteration (carried into the next round)
};

}  // namespace

EnergyFigures energy_figures(const MeshModel& model) {
  const BasisTable B = basis_table(model.degree(), energy_rule(model.degree(), kLatticeWeight));
  EnergyFigures f;
  const auto values = model.current();
  double sum_mean = 0;
  for (std::size_t t = 0; t < model.triangles(); ++t) {
    ElementEnergy E(model, B, t);
    E.certify = false;
    std::vector<const double*> params;
    for (int b : E.blocks) params.push_back(values[std::size_t(b)]);
    std::vector<double> x(B.per), y(B.per), w(model.rational() ? B.per : 0);
    E.net(params.data(), x.data(), y.data(), w.data());
    std::vector<double> res(ElementEnergy::residual_count(B));
    if (E(params.data(), res.data()))
      for (const double r : res) f.objective += r * r - kResidualFloor;
    else
      f.objective = std::numeric_limits<double>::infinity();
    double mean = 0, mx = 0;
    for (std::size_t k = 0; k < B.rule.size(); ++k) {
      double e;
      if (!energy_at(B, k, x.data(), y.data(), model.rational() ? w.data() : nullptr, &e))
        e = std::numeric_limits<double>::infinity();
      mean += B.rule[k].weight * e;
      mx = std::max(mx, e);
    }
    sum_mean += mean;
    f.max = std::max(f.max, mx);
    ++f.elements;
  }
  f.mean = f.elements ? sum_mean / double(f.elements) : 0;
  return f;
}

GeometricStats optimize_geometry_ceres(MeshModel& model, const GeometricOptions& opt) {
  GeometricStats st;
  const auto t0 = Clock::now();
  if (opt.objective_before) st.objective_before = energy_figures(model).objective;
  const BasisTable B = basis_table(model.degree(), energy_rule(model.degree(), kLatticeWeight));
  MeshModel::BlockValues scratch = model.current();
  const EnclosureCache cache(model);
  std::vector<std::vector<double>> start;
  for (const auto& b : model.blocks()) start.push_back(b.value);

  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (auto& b : model.blocks()) problem.AddParameterBlock(b.value.data(), int(b.value.size()));
  std::size_t residual_blocks = 0;
  for (std::size_t t = 0; t < model.triangles(); ++t) {
    auto* E = new ElementEnergy(model, B, t);
    if (E->blocks.empty()) {  // nothing of this element can move
      delete E;
      continue;
    }
    E->stats = &st.certify;
    E->scratch = &scratch;
    E->cache = &cache;
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ElementEnergy, 4>(E);
    std::vector<double*> ptrs;
    for (int b : E->blocks) {
      cost->AddParameterBlock(int(model.blocks()[std::size_t(b)].value.size()));
      ptrs.push_back(model.blocks()[std::size_t(b)].value.data());
    }
    cost->SetNumResiduals(int(ElementEnergy::residual_count(B)));
    // Compressed to m + 1 rows (optimize/compressed_cost.hpp: the same cost,
    // gradient and Gauss-Newton matrix, so the same LM steps up to rounding).
    if (CompressedElementCost::worth_it(*cost))
      problem.AddResidualBlock(new CompressedElementCost(cost, E), nullptr, ptrs);
    else
      problem.AddResidualBlock(cost, nullptr, ptrs);
    ++residual_blocks;
  }
  if (residual_blocks == 0 || model.blocks().empty()) {
    st.termination = "nothing to optimise (no free variable)";
    if (opt.objective_after) st.objective_after = opt.objective_before ? st.objective_before : energy_figures(model).objective;
    st.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return st;
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // The LM step: conjugate gradients on the normal equations (CGNR) with a
  // Jacobi preconditioner, ended by Ceres' inexact-Newton forcing rule, not a
  // sparse Cholesky factorisation. Measured (perf, C1000 float, 4 remeshing
  // iterations): the factorisation grows superlinearly with the element
  // count: ~16 ms per factorisation at 2,300 elements, ~1 s at 24,600 (AMD
  // ordering, Eigen's simplicial LDL^T; 46 % of all CPU; with CHOLMOD it ran
  // supernodal on ATLAS with OpenMP threads, not single-threaded). CGNR: C1000
  // 44.4 -> 22.2 CPU s at the same accepted steps and the same quality
  // figures (min scaled Jacobian 3.07e-4 both, max E_conf 1,813 vs 1,810).
  // The step is inexact either way (LM); every candidate is still certified.
  so.linear_solver_type = ceres::CGNR;
  so.preconditioner_type = ceres::JACOBI;
  so.max_num_iterations = opt.iterations;
  so.function_tolerance = opt.function_tolerance;
  // A refused (irregular) candidate shrinks the radius (Ceres halves it, then
  // faster on consecutive refusals); the step length tolerance must not end
  // the solve there, only the objective's relative decrease or the budget.
  so.parameter_tolerance = 1e-15;
  so.gradient_tolerance = 1e-14;
  so.min_trust_region_radius = 1e-60;
  so.num_threads = 1;  // single-threaded (issue 12's benchmark)
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  Progress progress(st, opt.progress);
  so.callbacks.push_back(&progress);
  // Rounds: a global step is limited by the element closest to folding (the
  // trust region shrinks for everyone when one element refuses). A solve
  // ends as soon as an element is refused kFreezeAfter times (after the
  // first accepted step); the variables of such elements are then held fixed
  // (ceres SetParameterBlockConstant) and the rest is solved again, the
  // trust region radius carried over. Measured on C, 100 curves, exact: one
  // element refused 30 of 41 steps and the objective stalled at 79,205
  // (57,256 with rounds).
  std::vector<bool> frozen(model.blocks().size(), false);
  // The rounds with fixed elements may use 70 % of the budget; the rest is a
  // last round with every variable free again (the fixed elements' neighbours
  // have moved, so they may have room now).
  int budget = opt.iterations, final_budget = opt.iterations - (7 * opt.iterations) / 10;
  bool any_frozen = false;
  for (int round = 0; round < kMaxRounds && budget > 0; ++round) {
    const bool last = any_frozen && budget <= final_budget;
    if (last)
      for (std::size_t b = 0; b < frozen.size(); ++b)
        if (frozen[b]) problem.SetParameterBlockVariable(model.blocks()[b].value.data()), frozen[b] = false;
    so.max_num_iterations = last || !any_frozen ? budget : std::max(1, budget - final_budget);
    const std::size_t refusals_before = st.certify.refused_triangles.size();
    if (!progress.round_start_pending) progress.round_start = refusals_before;
    progress.stopped_for_freeze = false;
    if (round > 0) so.initial_trust_region_radius = progress.radius;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    const int its = std::max(0, int(summary.iterations.size()) - 1);
    st.iterations += its;
    budget -= std::max(its, 1);
    st.termination = summary.message;
    ++st.rounds;
    if (opt.progress) std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());
    std::map<std::size_t, int> times;
    for (std::size_t i = std::max(refusals_before, progress.round_start); i < st.certify.refused_triangles.size(); ++i)
      ++times[st.certify.refused_triangles[i]];
    bool more = false;
    for (const auto& [t, k] : times) {
      if (k < kFreezeAfter) continue;
      ++st.frozen_elements;
      for (const int b : model.triangle_blocks(t))
        if (!frozen[std::size_t(b)]) {
          frozen[std::size_t(b)] = true;
          problem.SetParameterBlockConstant(model.blocks()[std::size_t(b)].value.data());
          more = true;
        }
    }
    any_frozen |= more;
    if (last || (!progress.stopped_for_freeze && !any_frozen)) break;
    if (!more && !progress.stopped_for_freeze) {
      // Converged with elements fixed: the last round frees them.
      budget = std::min(budget, final_budget);
      if (budget <= 0) break;
    }
  }

  // Ceres leaves the last accepted state in the blocks; it was certified when
  // it was a candidate. Certify it once more as a whole before it is used.
  st.reverted = !certify_all(model, model.current(), st.certify, &cache);
  if (st.reverted)
    for (std::size_t b = 0; b < start.size(); ++b) model.blocks()[b].value = start[b];
  if (opt.objective_after) st.objective_after = energy_figures(model).objective;
  st.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return st;
}

}  // namespace bguard::opt
