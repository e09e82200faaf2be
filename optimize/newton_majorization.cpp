#include "optimize/newton_majorization.hpp"

#include <ceres/dynamic_autodiff_cost_function.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "optimize/element_energy.hpp"
#include "optimize/enclosure_net.hpp"
#include "optimize/quadrature.hpp"

namespace bguard::opt {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kLatticeWeightNewton = 0.1;  // as geometric_ceres.cpp

/// J_phi entries at every sample point (4 K) and the uniformity residuals (K).
struct ElementJacobians {
  ElementEnergy E;
  explicit ElementJacobians(const ElementEnergy& e) : E(e) {}
  template <class T>
  bool operator()(T const* const* params, T* out) const {
    const BasisTable& B = *E.basis;
    const std::size_t K = B.rule.size();
    std::vector<T>& x = scratch_buffer<T>(3);  // as ElementEnergy::operator() (no allocation per call)
    std::vector<T>& y = scratch_buffer<T>(4);
    std::vector<T>& w = scratch_buffer<T>(5);
    std::vector<T>& det = scratch_buffer<T>(6);
    x.resize(B.per), y.resize(B.per), w.resize(E.model->rational() ? B.per : 0), det.resize(K);
    E.net(params, x.data(), y.data(), w.data());
    T mean(0.0);
    for (std::size_t k = 0; k < K; ++k) {
      T xu, xv, yu, yv;
      jacobian_at(B, k, x.data(), y.data(), E.model->rational() ? w.data() : static_cast<const T*>(nullptr), xu, xv, yu, yv);
      out[4 * k] = xu, out[4 * k + 1] = xv, out[4 * k + 2] = yu, out[4 * k + 3] = yv;
      det[k] = xu * yv - xv * yu;
      if (!(det[k] > 0.0)) return false;
      mean += B.rule[k].weight * det[k];
    }
    mean /= B.total_weight;
    for (std::size_t k = 0; k < K; ++k) {
      T u = det[k] / mean + mean / det[k] - 2.0;
      if (u < 0.0) u = u * 0.0;
      using std::sqrt;
      out[4 * K + k] = sqrt(kDetUniformityWeight * B.rule[k].weight * u + kResidualFloor);
    }
    return true;
  }
};

/// Majorizer gradient and Hessian of E_conf in phi = (xu, xv, yu, yv); false if det <= 0.
bool majorizer(const double* phi, double* e, double grad[4], double hess[16]) {
  const double s3 = std::sqrt(3.0);
  // j = A phi: J_tau = J_phi J_psi.
  const double A[16] = {1, 0, 0, 0, -1 / s3, 2 / s3, 0, 0, 0, 0, 1, 0, 0, 0, -1 / s3, 2 / s3};
  double j[4];
  for (int r = 0; r < 4; ++r) j[r] = A[4 * r] * phi[0] + A[4 * r + 1] * phi[1] + A[4 * r + 2] * phi[2] + A[4 * r + 3] * phi[3];
  // j = (J00, J01, J10, J11)
  const double u = std::sqrt(j[0] * j[0] + j[1] * j[1] + j[2] * j[2] + j[3] * j[3]);
  const double v = j[0] * j[3] - j[1] * j[2];
  if (!(v > 0) || !(u > 0)) return false;
  *e = u * u / v;
  const double hu = 2 * u / v, hv = -u * u / (v * v);
  const double huu = 2 / v, huv = -2 * u / (v * v), hvv = 2 * u * u / (v * v * v);
  double du[4], dv[4] = {j[3], -j[2], -j[1], j[0]};
  for (int r = 0; r < 4; ++r) du[r] = j[r] / u;
  double Hj[16];
  // Hess(g-_v) = -1/2 [[1,0,0,-1],[0,1,1,0],[0,1,1,0],[-1,0,0,1]]
  const double Gm[16] = {-0.5, 0, 0, 0.5, 0, -0.5, -0.5, 0, 0, -0.5, -0.5, 0, 0.5, 0, 0, -0.5};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      Hj[4 * r + c] = huu * du[r] * du[c] + huv * (du[r] * dv[c] + dv[r] * du[c]) + hvv * dv[r] * dv[c] +
                      hu * ((r == c ? 1.0 : 0.0) - du[r] * du[c]) / u + hv * Gm[4 * r + c];
  double gj[4];
  for (int r = 0; r < 4; ++r) gj[r] = hu * du[r] + hv * dv[r];
  // Back to phi: grad = A^T gj, hess = A^T Hj A.
  for (int c = 0; c < 4; ++c) {
    grad[c] = 0;
    for (int r = 0; r < 4; ++r) grad[c] += A[4 * r + c] * gj[r];
  }
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      double s = 0;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) s += A[4 * r + a] * Hj[4 * r + c] * A[4 * c + b];
      hess[4 * a + b] = s;
    }
  return true;
}

}  // namespace

GeometricStats optimize_geometry_newton(MeshModel& model, const GeometricOptions& opt) {
  GeometricStats st;
  const auto t0 = Clock::now();
  const BasisTable B = basis_table(model.degree(), energy_rule(model.degree(), kLatticeWeightNewton));
  const std::size_t K = B.rule.size();
  const EnclosureCache cache(model);
  MeshModel::BlockValues scratch = model.current();
  // Global indices of the block entries.
  std::vector<std::size_t> offset(model.blocks().size() + 1, 0);
  for (std::size_t b = 0; b < model.blocks().size(); ++b) offset[b + 1] = offset[b] + model.blocks()[b].value.size();
  const std::size_t N = offset.back();
  struct Elem {
    std::unique_ptr<ElementEnergy> energy;
    std::unique_ptr<ceres::DynamicAutoDiffCostFunction<ElementJacobians, 4>> jac;
  };
  std::vector<Elem> elems;
  for (std::size_t t = 0; t < model.triangles(); ++t) {
    Elem e;
    e.energy = std::make_unique<ElementEnergy>(model, B, t);
    if (e.energy->blocks.empty()) continue;
    e.energy->stats = &st.certify;
    e.energy->scratch = &scratch;
    e.energy->cache = &cache;
    e.jac = std::make_unique<ceres::DynamicAutoDiffCostFunction<ElementJacobians, 4>>(
        new ElementJacobians(*e.energy), ceres::TAKE_OWNERSHIP);
    for (int b : e.energy->blocks) e.jac->AddParameterBlock(int(model.blocks()[std::size_t(b)].value.size()));
    e.jac->SetNumResiduals(int(5 * K));
    elems.push_back(std::move(e));
  }
  auto params_of = [&](const Elem& e, const std::vector<double>& x) {
    std::vector<const double*> p;
    for (int b : e.energy->blocks) p.push_back(x.data() + offset[std::size_t(b)]);
    return p;
  };
  std::vector<double> x(N);
  for (std::size_t b = 0; b < model.blocks().size(); ++b)
    std::copy(model.blocks()[b].value.begin(), model.blocks()[b].value.end(), x.begin() + long(offset[b]));
  // The objective (certified: +inf when an element is not certified regular).
  auto objective = [&](const std::vector<double>& y, bool certify) {
    double f = 0;
    std::vector<double> res(ElementEnergy::residual_count(B));
    for (auto& e : elems) {
      e.energy->certify = certify;
      const auto p = params_of(e, y);
      const bool ok = (*e.energy)(p.data(), res.data());
      e.energy->certify = true;
      if (!ok) return std::numeric_limits<double>::infinity();
      for (const double r : res) f += r * r - kResidualFloor;
    }
    return f;
  };
  double f = objective(x, false);
  st.objective_before = f;
  if (N == 0) {
    st.objective_after = f;
    st.termination = "nothing to optimise (no free variable)";
    return st;
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analysed = false;
  for (int it = 0; it < opt.iterations; ++it) {
    // Assemble gradient and majorizer Hessian.
    Eigen::VectorXd g = Eigen::VectorXd::Zero(long(N));
    std::vector<Eigen::Triplet<double>> trip;
    std::vector<double> out(5 * K);
    for (auto& e : elems) {
      const auto p = params_of(e, x);
      std::vector<std::size_t> idx;
      for (int b : e.energy->blocks)
        for (std::size_t i = 0; i < model.blocks()[std::size_t(b)].value.size(); ++i) idx.push_back(offset[std::size_t(b)] + i);
      const std::size_t m = idx.size();
      std::vector<std::vector<double>> jb(e.energy->blocks.size());
      std::vector<double*> jp;
      for (std::size_t i = 0; i < jb.size(); ++i) {
        jb[i].assign(5 * K * model.blocks()[std::size_t(e.energy->blocks[i])].value.size(), 0.0);
        jp.push_back(jb[i].data());
      }
      if (!e.jac->Evaluate(p.data(), out.data(), jp.data())) {  // det J <= 0 at a sample: not a certified state
        st.termination = "a state without positive det J at a sample point (never expected)";
        it = opt.iterations;
        break;
      }
      // D(out row) / d(local param col), row-major per block.
      auto D = [&](std::size_t row, std::size_t col) {
        std::size_t c = col;
        for (std::size_t i = 0; i < jb.size(); ++i) {
          const std::size_t sz = model.blocks()[std::size_t(e.energy->blocks[i])].value.size();
          if (c < sz) return jb[i][row * sz + c];
          c -= sz;
        }
        return 0.0;
      };
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
      Eigen::VectorXd ge = Eigen::VectorXd::Zero(long(m));
      for (std::size_t k = 0; k < K; ++k) {
        double ek, gk[4], hk[16];
        if (!majorizer(&out[4 * k], &ek, gk, hk)) continue;
        Eigen::MatrixXd Dp(4, static_cast<Eigen::Index>(m));
        for (int r = 0; r < 4; ++r)
          for (std::size_t c = 0; c < m; ++c) Dp(r, long(c)) = D(4 * k + std::size_t(r), c);
        const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> Hk(hk);
        const Eigen::Map<const Eigen::Vector4d> Gk(gk);
        const double wk = B.rule[k].weight;
        H += wk * Dp.transpose() * Hk * Dp;
        ge += wk * Dp.transpose() * Gk;
        // Uniformity residual (Gauss-Newton): objective r^2.
        Eigen::RowVectorXd Jr(static_cast<Eigen::Index>(m));
        for (std::size_t c = 0; c < m; ++c) Jr(long(c)) = D(4 * K + k, c);
        H += 2 * Jr.transpose() * Jr;
        ge += 2 * out[4 * K + k] * Jr.transpose();
      }
      for (std::size_t a = 0; a < m; ++a) {
        g(long(idx[a])) += ge(long(a));
        for (std::size_t b = 0; b < m; ++b)
          if (H(long(a), long(b)) != 0) trip.emplace_back(long(idx[a]), long(idx[b]), H(long(a), long(b)));
      }
    }
    if (it >= opt.iterations) break;
    Eigen::SparseMatrix<double> Hs(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(N));
    Hs.setFromTriplets(trip.begin(), trip.end());
    double dmax = 0;
    for (long i = 0; i < long(N); ++i) dmax = std::max(dmax, Hs.coeff(i, i));
    for (long i = 0; i < long(N); ++i) Hs.coeffRef(i, i) += 1e-10 * dmax + 1e-300;
    if (!analysed) solver.analyzePattern(Hs), analysed = true;
    solver.factorize(Hs);
    if (solver.info() != Eigen::Success) {
      st.termination = "factorisation failed";
      break;
    }
    const Eigen::VectorXd d = solver.solve(-g);
    const double slope = g.dot(d);
    // Backtracking line search with certification.
    double alpha = 1;
    bool accepted = false;
    std::vector<double> y(N);
    for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
      for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + alpha * d(long(i));
      const double fy = objective(y, true);
      if (std::isfinite(fy) && fy <= f + 1e-4 * alpha * slope) {
        accepted = true;
        ++st.accepted_steps;
        x.swap(y);
        const double rel = (f - fy) / std::max(f, 1e-300);
        f = fy;
        if (opt.progress)
          std::fprintf(stderr, "  optimize (newton): iteration %d: objective %.6g, step %.3g, %.0f ms\n", it + 1, f, alpha,
                       std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (rel < opt.function_tolerance) it = opt.iterations;
        break;
      }
      if (!std::isfinite(fy)) ++st.rejected_irregular;
      else ++st.rejected_other;
    }
    ++st.iterations;
    if (!accepted) {
      st.termination = "line search found no decrease";
      break;
    }
  }
  if (st.termination.empty()) st.termination = "iteration budget or relative decrease reached";
  for (std::size_t b = 0; b < model.blocks().size(); ++b)
    std::copy(x.begin() + long(offset[b]), x.begin() + long(offset[b + 1]), model.blocks()[b].value.begin());
  // Certify the final state as a whole (every accepted candidate was).
  st.reverted = !certify_all(model, model.current(), st.certify, &cache);
  if (st.reverted)
    for (std::size_t b = 0; b < model.blocks().size(); ++b) model.blocks()[b].value = model.blocks()[b].initial;
  st.objective_after = objective(x, false);
  st.rounds = 1;
  st.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return st;
}

}  // namespace bguard::opt
