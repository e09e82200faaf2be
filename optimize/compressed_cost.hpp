// One element's residual block with its rows compressed for Ceres (App. C.1's
// Levenberg-Marquardt minimisation, optimize/geometric_ceres.hpp).
//
// The element's 2K residuals r (E_conf and det J uniformity samples,
// optimize/element_energy.hpp; K = 26 for cubics) and their Jacobian A
// (2K x m, m <= 20 variables for a cubic) become m + 1 rows: with A = QR
// (Householder), the first m residuals are (Q^T r)_1..m with Jacobian R, and
// one more residual is the norm of the rest of Q^T r, with a zero derivative.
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
#include <memory>
#include <vector>

#include "optimize/element_energy.hpp"

namespace bguard::opt {

using ElementAutoDiffCost = ceres::DynamicAutoDiffCostFunction<ElementEnergy, 4>;

/// Householder QR in place: A (m x n, row-major, row stride lda, m >= n)
/// becomes R in its upper n x n triangle (below it: unspecified), and r (m
/// entries) becomes Q^T r. Row-major so that the inner loops (v^T A and the
/// rank-1 update, over the columns of a row) are independent per column and
/// vectorise without reassociating a sum: Eigen's unblocked QR on these
/// 52 x 20 blocks was 14 % of all CPU (perf, C100), a column-major loop with
/// a dot product per column 19 %. (This one and Eigen's took the same CPU
/// time on C100, interleaved perf stat task-clock; it needs no copy into a
/// column-major matrix.)
inline void householder_reduce(double* A, int m, int n, int lda, double* r) {
  thread_local std::vector<double> w;
  w.resize(std::size_t(n));
  for (int j = 0; j < n; ++j) {
    auto at = [&](int i, int k) -> double& { return A[std::size_t(i) * std::size_t(lda) + std::size_t(k)]; };
    double norm2 = 0;
    for (int i = j; i < m; ++i) norm2 += at(i, j) * at(i, j);
    if (norm2 == 0) continue;  // a zero column: nothing to eliminate
    const double alpha = at(j, j) > 0 ? -std::sqrt(norm2) : std::sqrt(norm2);  // no cancellation in v_0 = a_jj - alpha
    at(j, j) -= alpha;  // v = a_j - alpha e_j, in place in column j
    const double tau = 2 / (-2 * alpha * at(j, j));  // |v|^2 = 2 alpha (alpha - a_jj) = -2 alpha v_0
    std::fill(w.begin() + j + 1, w.end(), 0.0);
    double wr = 0;
    for (int i = j; i < m; ++i) {
      const double vi = at(i, j);
      const double* row = &at(i, 0);
      for (int k = j + 1; k < n; ++k) w[std::size_t(k)] += vi * row[k];
      wr += vi * r[i];
    }
    for (int k = j + 1; k < n; ++k) w[std::size_t(k)] *= tau;
    wr *= tau;
    for (int i = j; i < m; ++i) {
      const double vi = at(i, j);
      double* row = &at(i, 0);
      for (int k = j + 1; k < n; ++k) row[k] -= w[std::size_t(k)] * vi;
      r[i] -= wr * vi;
    }
    at(j, j) = alpha;
  }
}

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
    thread_local std::vector<double> A;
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
    // for blocks held constant), stacked column-major as A.
    jbuf.resize(std::size_t(rows_) * std::size_t(cols_));
    jptr.assign(sizes.size(), nullptr);
    int active = 0;
    for (std::size_t b = 0; b < sizes.size(); ++b)
      if (jacobians[b]) jptr[b] = jbuf.data() + std::size_t(rows_) * std::size_t(active), active += sizes[b];
    if (!inner_->Evaluate(params, r.data(), jptr.data())) return false;
    A.resize(std::size_t(rows_) * std::size_t(active));
    for (std::size_t b = 0, c0 = 0; b < sizes.size(); ++b) {
      if (!jptr[b]) continue;
      const double* J = jptr[b];
      const std::size_t sb = std::size_t(sizes[b]);
      for (int i = 0; i < rows_; ++i)
        for (std::size_t k = 0; k < sb; ++k) A[std::size_t(i) * std::size_t(active) + c0 + k] = J[std::size_t(i) * sb + k];
      c0 += sb;
    }
    return compress(A.data(), active, r.data(), residuals, jacobians);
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
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    thread_local RowMat S, An;
    thread_local Eigen::VectorXd r;
    thread_local std::vector<double> x, y, det, rv;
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
    S.setZero(long(P2), long(P2));  // max size (m <= 2P): no reallocation per element
    for (int c0 = 0; c0 < std::max(active, 1); c0 += 4) {
      for (std::size_t b = 0; b < sizes.size(); ++b)
        for (int i = 0; i < sizes[b]; ++i) {
          J4 v(params[b][i]);
          const int d = col_of[b] < 0 ? -1 : col_of[b] + i - c0;
          if (d >= 0 && d < 4) v.v[d] = 1.0;
          jp[b][std::size_t(i)] = v;
        }
      E.net(jptr.data(), X.data(), Y.data(), static_cast<J4*>(nullptr));
      for (std::size_t q = 0; q < P; ++q) {
        for (int d = 0; d < 4 && c0 + d < active; ++d) S(long(q), c0 + d) = X[q].v[d], S(long(P + q), c0 + d) = Y[q].v[d];
        x[q] = X[q].a, y[q] = Y[q].a;
      }
    }
    // Residuals and A_net (rows: K E_conf samples, then K uniformity
    // samples; columns: x_0..x_{P-1}, y_0..y_{P-1}), as ElementEnergy.
    static const double s3 = std::sqrt(3.0);
    r.resize(rows_);
    rv.resize(std::size_t(rows_));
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
    // A = A_net S (rows_ x active), then one QR as for the automatic Jacobian.
    thread_local RowMat A;
    A.noalias() = An * S.leftCols(active);
    for (long i = 0; i < rows_; ++i) rv[std::size_t(i)] = r(i);
    return compress(A.data(), active, rv.data(), residuals, jacobians);
  }

  /// From A (rows_ x active, row-major) and r: QR, then Ceres' rows.
  bool compress(double* A, int active, double* rr, double* residuals, double** jacobians) const {
    const int out_rows = cols_ + 1;
    householder_reduce(A, rows_, active, active, rr);
    std::fill(residuals, residuals + out_rows, 0.0);
    double rest2 = 0;
    for (int i = 0; i < active; ++i) residuals[i] = rr[i];
    for (int i = active; i < rows_; ++i) rest2 += rr[i] * rr[i];
    residuals[active] = std::sqrt(rest2);
    write_jacobians(A, active, active, jacobians);
    return true;
  }

  /// The first n rows of an upper triangular R (row-major, row stride lda) into
  /// Ceres' row-major per-block Jacobians (variable blocks in order), the
  /// other rows 0.
  void write_jacobians(const double* R, int lda, int n, double** jacobians) const { write(R, lda, n, jacobians, true); }
  /// The same for a full n x n matrix.
  void write_full(const double* R, int lda, int n, double** jacobians) const { write(R, lda, n, jacobians, false); }
  void write(const double* R, int lda, int n, double** jacobians, bool upper) const {
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    const std::size_t out_rows = std::size_t(cols_ + 1);
    for (std::size_t b = 0, c0 = 0; b < sizes.size(); ++b) {
      if (!jacobians[b]) continue;
      const std::size_t sb = std::size_t(sizes[b]);
      double* J = jacobians[b];
      std::fill(J, J + out_rows * sb, 0.0);
      for (std::size_t k = 0; k < sb; ++k) {
        const std::size_t col = c0 + k;
        const std::size_t last = upper ? std::min(col + 1, std::size_t(n)) : std::size_t(n);
        for (std::size_t i = 0; i < last; ++i) J[i * sb + k] = R[i * std::size_t(lda) + col];
      }
      c0 += sb;
    }
  }

  std::unique_ptr<ElementAutoDiffCost> inner_;
  const ElementEnergy* energy_ = nullptr;
  bool analytic_ = false;
  int rows_ = 0, cols_ = 0;
};

}  // namespace bguard::opt
