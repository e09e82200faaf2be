// One element's residual block with its rows compressed for Ceres (App. C.1's
// Levenberg-Marquardt minimisation, optimize/geometric_ceres.hpp).
//
// The element's 2K residuals r (E_conf and det J uniformity samples,
// optimize/element_energy.hpp; K = 26 for cubics) and their Jacobian A
// (2K x m, m <= 20 variables for a cubic) become m + 1 rows: with A = QR
// (Householder), the first m residuals are (Q^T r)_1..m with Jacobian R, and
// one more residual is the norm of the rest of Q^T r, with a zero derivative.
// Both come from one Eigen HouseholderQR of [A | r] (2K x (m + 1)): its
// first m reflections are A's, applied to r as well, so R's last column is
// (Q^T r)_1..m above the diagonal, and the last reflection folds the rest of
// Q^T r into the diagonal entry, |R_{m,m}| = |(Q^T r)_{m+1..2K}|.
// Then the cost 1/2 |r|^2, the gradient A^T r = R^T (Q^T r)_1..m, the
// Gauss-Newton matrix A^T A = R^T R, and so the column norms (Jacobi scaling
// and preconditioner) and the LM model's decrease are those of the
// uncompressed block: Ceres takes the same steps up to rounding. CGNR's
// products J x and J^T y, most of the linear solve, touch m + 1 instead of
// 2K rows per element. A residual-only evaluation (a candidate's cost, with
// its certificate) returns (|r|, 0, ..., 0): only the cost is used there.
#pragma once

#include <ceres/dynamic_autodiff_cost_function.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>
#include <memory>
#include <vector>

#include "optimize/element_energy.hpp"

namespace bguard::opt {

using ElementAutoDiffCost = ceres::DynamicAutoDiffCostFunction<ElementEnergy, 4>;

class CompressedElementCost : public ceres::CostFunction {
 public:
  /// Takes ownership of `inner` (its parameter blocks and residual count set);
  /// `energy` is inner's functor. `analytic`: polynomial meshes take their
  /// Jacobian in closed form (analytic_jacobian below), rational ones by
  /// automatic differentiation.
  CompressedElementCost(ElementAutoDiffCost* inner, const ElementEnergy* energy, bool analytic = true)
      : inner_(inner), energy_(energy), rows_(inner->num_residuals()) {
    for (const int32_t s : inner->parameter_block_sizes()) mutable_parameter_block_sizes()->push_back(s), cols_ += s;
    set_num_residuals(cols_ + 1);
    analytic_ = analytic && energy_ && !energy_->model->rational() &&
                2 * energy_->basis->per < std::size_t(rows_) && cols_ <= int(2 * energy_->basis->per);
    if (analytic_) {
      // S depends on the variables only through a sliding vertex's curve
      // parameter (its position and its curve edges' restrictions); every
      // other variable moves the net linearly (free points, side vertices,
      // straight sides, affine faces). Without one, S is computed once.
      const MeshModel& m = *energy_->model;
      s_constant_ = true;
      for (const auto v : m.input().triangles[energy_->t])
        if (m.vertices()[std::size_t(v)].kind == VertexKind::on_curve) s_constant_ = false;
    }
  }

  /// Whether compression removes rows (m + 1 < 2K).
  static bool worth_it(const ElementAutoDiffCost& inner) {
    int m = 0;
    for (const int32_t s : inner.parameter_block_sizes()) m += s;
    return m + 1 < inner.num_residuals();
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    thread_local std::vector<double> r, jbuf;
    thread_local std::vector<double*> jptr;
    r.resize(std::size_t(rows_));
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    const int out_rows = cols_ + 1;
    if (!jacobians) {
      if (!inner_->Evaluate(params, r.data(), nullptr)) return false;
      double ss = 0;
      for (const double v : r) ss += v * v;
      residuals[0] = std::sqrt(ss);
      std::fill(residuals + 1, residuals + out_rows, 0.0);
      return true;
    }
    if (analytic_) return analytic_jacobian(params, residuals, jacobians);
    // The inner Jacobian of the variable blocks only (Ceres passes nullptr
    // for blocks held constant), stacked as the columns of M = [A | r].
    jbuf.resize(std::size_t(rows_) * std::size_t(cols_));
    jptr.assign(sizes.size(), nullptr);
    int active = 0;
    for (std::size_t b = 0; b < sizes.size(); ++b)
      if (jacobians[b]) jptr[b] = jbuf.data() + std::size_t(rows_) * std::size_t(active), active += sizes[b];
    if (!inner_->Evaluate(params, r.data(), jptr.data())) return false;
    Eigen::MatrixXd& M = block_matrix();
    M.resize(rows_, active + 1);
    for (std::size_t b = 0, c0 = 0; b < sizes.size(); ++b) {
      if (!jptr[b]) continue;
      M.middleCols(long(c0), sizes[b]) = Eigen::Map<const RowMat>(jptr[b], rows_, sizes[b]);
      c0 += std::size_t(sizes[b]);
    }
    M.col(active) = Eigen::Map<const Eigen::VectorXd>(r.data(), rows_);
    return compress(active, residuals, jacobians);
  }

 private:
  /// Polynomial meshes: the residuals' Jacobian in closed form. The net's
  /// 2P coordinates (P control points) depend on the m variables through
  /// S = d(x, y)/d(variables) (linear in the free control points and side
  /// coordinates, a curve's derivative for sliding parameters: taken by Jets
  /// of the net alone, ceil(m / 4) passes of a few hundred operations); each
  /// residual depends on the net only through J_phi at its sample point
  /// (App. A.1: linear in the net), so A = A_net S with A_net (2K x 2P) in
  /// closed form from E_conf = tr(J_tau^T J_tau) / det J_tau (App. C.1) and
  /// the det uniformity term (element_energy.hpp), instead of the whole
  /// energy in Jets (5 passes for a cubic element with 20 variables).
  /// Then the same QR compression. Checked against the automatic Jacobian
  /// (tests/optimize/test_optimize.cpp).
  bool analytic_jacobian(double const* const* params, double* residuals, double** jacobians) const {
    const ElementEnergy& E = *energy_;
    const BasisTable& B = *E.basis;
    const std::size_t P = B.per, K = B.rule.size(), P2 = 2 * P;
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    using J4 = ceres::Jet<double, 4>;
    thread_local std::vector<std::vector<J4>> jp;
    thread_local std::vector<const J4*> jptr;
    thread_local std::vector<J4> X, Y;
    thread_local RowMat S;
    thread_local Eigen::MatrixXd An;  // column-major: A's columns are sums of its columns
    thread_local Eigen::VectorXd r;
    thread_local std::vector<double> x, y, det;
    thread_local std::vector<int> col_of;  // block b's first column among the variable blocks, -1 if held
    // S, 2P x active, by Jets of the net over chunks of 4 variable columns.
    col_of.assign(sizes.size(), -1);
    int active = 0;
    for (std::size_t b = 0; b < sizes.size(); ++b)
      if (jacobians[b]) col_of[b] = active, active += sizes[b];
    jp.resize(sizes.size());
    jptr.resize(sizes.size());
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      jp[b].resize(std::size_t(sizes[b]));
      jptr[b] = jp[b].data();
    }
    X.resize(P), Y.resize(P), x.resize(P), y.resize(P);
    // S's nonzeros per variable column, (net coordinate, value): the cached
    // ones (s_cols_) or this evaluation's (scratch).
    thread_local std::vector<std::vector<std::pair<int, double>>> scratch;
    thread_local std::vector<const std::vector<std::pair<int, double>>*> cols;
    cols.assign(std::size_t(active), nullptr);
    auto jets = [&](const std::vector<int>& first, int ncols) {
      // Columns [c0, c0 + 4) seeded in the blocks whose first column is first[b] (-1: held).
      S.setZero(long(P2), long(P2));  // max size (ncols <= 2P): no reallocation per element
      for (int c0 = 0; c0 < std::max(ncols, 1); c0 += 4) {
        for (std::size_t b = 0; b < sizes.size(); ++b)
          for (int i = 0; i < sizes[b]; ++i) {
            J4 v(params[b][i]);
            const int d = first[b] < 0 ? -1 : first[b] + i - c0;
            if (d >= 0 && d < 4) v.v[d] = 1.0;
            jp[b][std::size_t(i)] = v;
          }
        E.net(jptr.data(), X.data(), Y.data(), static_cast<J4*>(nullptr));
        for (std::size_t q = 0; q < P; ++q) {
          for (int d = 0; d < 4 && c0 + d < ncols; ++d) S(long(q), c0 + d) = X[q].v[d], S(long(P + q), c0 + d) = Y[q].v[d];
          x[q] = X[q].a, y[q] = Y[q].a;
        }
      }
    };
    auto nonzeros = [&](int c, std::vector<std::pair<int, double>>& out) {
      out.clear();
      for (long q = 0; q < long(P2); ++q)
        if (S(q, c) != 0.0) out.emplace_back(int(q), S(q, c));
    };
    if (s_constant_) {
      if (!s_cached_) {  // every block's columns, once (held blocks included)
        std::vector<int> all(sizes.size());
        int total = 0;
        for (std::size_t b = 0; b < sizes.size(); ++b) all[b] = total, total += sizes[b];
        jets(all, total);
        s_cols_.resize(std::size_t(total));
        for (int c = 0; c < total; ++c) nonzeros(c, s_cols_[std::size_t(c)]);
        s_cached_ = true;
      } else {
        E.net(params, x.data(), y.data(), static_cast<double*>(nullptr));
      }
      for (std::size_t b = 0, g = 0; b < sizes.size(); g += std::size_t(sizes[b]), ++b)
        if (col_of[b] >= 0)
          for (int i = 0; i < sizes[b]; ++i) cols[std::size_t(col_of[b] + i)] = &s_cols_[g + std::size_t(i)];
    } else {
      jets(col_of, active);
      scratch.resize(std::size_t(active));
      for (int c = 0; c < active; ++c) nonzeros(c, scratch[std::size_t(c)]), cols[std::size_t(c)] = &scratch[std::size_t(c)];
    }
    // Residuals and A_net (rows: K E_conf samples, then K uniformity
    // samples; columns: x_0..x_{P-1}, y_0..y_{P-1}), as ElementEnergy.
    static const double s3 = std::sqrt(3.0);
    r.resize(rows_);
    An.setZero(rows_, long(P2));
    det.resize(K);
    thread_local Eigen::MatrixXd Dd;  // d det_k / d(net), K x 2P
    Dd.resize(long(K), long(P2));
    double mean = 0;
    for (std::size_t k = 0; k < K; ++k) {
      const double* bu = &B.bu[k * P];
      const double* bv = &B.bv[k * P];
      double xu = 0, xv = 0, yu = 0, yv = 0;
      for (std::size_t q = 0; q < P; ++q) xu += bu[q] * x[q], xv += bv[q] * x[q], yu += bu[q] * y[q], yv += bv[q] * y[q];
      double d;
      const double e = conformal_distortion(xu, xv, yu, yv, &d);
      if (!(d > 0.0)) return false;  // as the automatic path: not regular at a sample
      det[k] = d;
      const double wk = B.rule[k].weight;
      double v = e - 2.0;
      const bool clamped = v < 0.0;
      if (clamped) v = 0.0;
      r(long(k)) = std::sqrt(wk * v + kResidualFloor);
      mean += wk * d;
      // dE/d(xu, xv, yu, yv): E = tr / (det 2/sqrt3).
      const double c1x = (2.0 * xv - xu) / s3, c1y = (2.0 * yv - yu) / s3;
      const double D = d * (2.0 / s3);
      const double dtr[4] = {2.0 * xu - 2.0 * c1x / s3, 4.0 * c1x / s3, 2.0 * yu - 2.0 * c1y / s3, 4.0 * c1y / s3};
      const double ddet[4] = {yv, -yu, -xv, xu};
      const double g = clamped ? 0.0 : wk / (2.0 * r(long(k)));
      double dE[4];
      for (int i = 0; i < 4; ++i) dE[i] = g * (dtr[i] - e * (2.0 / s3) * ddet[i]) / D;
      for (std::size_t q = 0; q < P; ++q) {
        An(long(k), long(q)) = dE[0] * bu[q] + dE[1] * bv[q];
        An(long(k), long(P + q)) = dE[2] * bu[q] + dE[3] * bv[q];
        Dd(long(k), long(q)) = yv * bu[q] - yu * bv[q];
        Dd(long(k), long(P + q)) = xu * bv[q] - xv * bu[q];
      }
    }
    mean /= B.total_weight;
    // d mean / d(net) = sum_j (w_j / W) d det_j / d(net).
    thread_local Eigen::RowVectorXd Dm;
    Dm.setZero(long(P2));
    for (std::size_t k = 0; k < K; ++k) Dm += (B.rule[k].weight / B.total_weight) * Dd.row(long(k));
    for (std::size_t k = 0; k < K; ++k) {
      const double d = det[k], wk = B.rule[k].weight;
      double u = d / mean + mean / d - 2.0;
      const bool clamped = u < 0.0;
      if (clamped) u = 0.0;
      const double rk = std::sqrt(kDetUniformityWeight * wk * u + kResidualFloor);
      r(long(K + k)) = rk;
      if (clamped) continue;
      const double g = kDetUniformityWeight * wk / (2.0 * rk);
      // u = d/m + m/d - 2: du = (1/m - m/d^2) dd + (1/d - d/m^2) dm.
      An.row(long(K + k)) = g * ((1.0 / mean - mean / (d * d)) * Dd.row(long(k)) + (1.0 / d - d / (mean * mean)) * Dm);
    }
    // M = [A_net S | r] (rows_ x (active + 1)), then one QR as for the
    // automatic Jacobian.
    // S is sparse: a free vertex, edge or face point's coordinate moves one
    // net coordinate, a sliding vertex's parameter the points of its curve
    // edges. So A's columns are short sums of A_net's columns, not a dense
    // product (callgrind, C 100 float: the dense GEMM was 6 % of all
    // instructions). Terms in the order of the net's coordinates.
    Eigen::MatrixXd& M = block_matrix();
    M.resize(rows_, active + 1);
    for (int c = 0; c < active; ++c) {
      auto col = M.col(c);
      bool first = true;
      for (const auto& [q, sq] : *cols[std::size_t(c)]) {
        if (first) col.noalias() = sq * An.col(q), first = false;
        else col.noalias() += sq * An.col(q);
      }
      if (first) col.setZero();
    }
    M.col(active) = r;
    return compress(active, residuals, jacobians);
  }

  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// The per-thread [A | r] (rows_ x (active + 1), column-major) that
  /// compress() factors.
  static Eigen::MatrixXd& block_matrix() {
    thread_local Eigen::MatrixXd M;
    return M;
  }

  /// From M = [A | r] (block_matrix()): its QR, then Ceres' rows (R, Q^T r).
  bool compress(int active, double* residuals, double** jacobians) const {
    thread_local Eigen::HouseholderQR<Eigen::MatrixXd> qr;
    qr.compute(block_matrix());
    const Eigen::MatrixXd& R = qr.matrixQR();  // R on and above the diagonal
    const int out_rows = cols_ + 1;
    std::fill(residuals, residuals + out_rows, 0.0);
    for (int i = 0; i < active; ++i) residuals[i] = R(i, active);
    residuals[active] = std::fabs(R(active, active));
    // R's first `active` columns into Ceres' row-major per-block Jacobians
    // (variable blocks in order), the rows below `active` 0.
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    for (std::size_t b = 0, c0 = 0; b < sizes.size(); ++b) {
      if (!jacobians[b]) continue;
      const std::size_t sb = std::size_t(sizes[b]);
      double* J = jacobians[b];
      std::fill(J, J + std::size_t(out_rows) * sb, 0.0);
      for (std::size_t k = 0; k < sb; ++k)
        for (std::size_t i = 0; i <= c0 + k; ++i) J[i * sb + k] = R(long(i), long(c0 + k));
      c0 += sb;
    }
    return true;
  }

  std::unique_ptr<ElementAutoDiffCost> inner_;
  const ElementEnergy* energy_ = nullptr;
  bool analytic_ = false;
  bool s_constant_ = false;  ///< S does not depend on the variables (no sliding vertex)
  /// S's nonzeros per column of every block (held ones included), computed at
  /// the first Jacobian evaluation when s_constant_. Mutable: Evaluate is
  /// const, and each residual block is evaluated by one thread at a time.
  mutable bool s_cached_ = false;
  mutable std::vector<std::vector<std::pair<int, double>>> s_cols_;
  int rows_ = 0, cols_ = 0;
};

}  // namespace bguard::opt
