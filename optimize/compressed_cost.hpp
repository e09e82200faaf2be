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

class CompressedElementCost : public ceres::CostFunction {
 public:
  /// Takes ownership of `inner` (its parameter blocks and residual count set).
  explicit CompressedElementCost(ElementAutoDiffCost* inner) : inner_(inner), rows_(inner->num_residuals()) {
    for (const int32_t s : inner->parameter_block_sizes()) mutable_parameter_block_sizes()->push_back(s), cols_ += s;
    set_num_residuals(cols_ + 1);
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
    thread_local Eigen::MatrixXd A;
    thread_local Eigen::VectorXd c;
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
    // The inner Jacobian of the variable blocks only (Ceres passes nullptr
    // for blocks held constant), stacked column-major as A.
    jbuf.resize(std::size_t(rows_) * std::size_t(cols_));
    jptr.assign(sizes.size(), nullptr);
    int active = 0;
    for (std::size_t b = 0; b < sizes.size(); ++b)
      if (jacobians[b]) jptr[b] = jbuf.data() + std::size_t(rows_) * std::size_t(active), active += sizes[b];
    if (!inner_->Evaluate(params, r.data(), jptr.data())) return false;
    A.resize(rows_, active);
    for (std::size_t b = 0, c0 = 0; b < sizes.size(); ++b) {
      if (!jptr[b]) continue;
      const double* J = jptr[b];
      const std::size_t sb = std::size_t(sizes[b]);
      for (int i = 0; i < rows_; ++i)
        for (std::size_t k = 0; k < sb; ++k) A(i, long(c0 + k)) = J[std::size_t(i) * sb + k];
      c0 += sb;
    }
    Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(A);  // in place: A holds R above its diagonal
    c = Eigen::Map<const Eigen::VectorXd>(r.data(), rows_);
    c.applyOnTheLeft(qr.householderQ().adjoint());
    std::fill(residuals, residuals + out_rows, 0.0);
    for (int i = 0; i < active; ++i) residuals[i] = c(i);
    residuals[active] = c.tail(rows_ - active).norm();
    for (std::size_t b = 0, c0 = 0; b < sizes.size(); ++b) {
      if (!jacobians[b]) continue;
      const std::size_t sb = std::size_t(sizes[b]);
      double* J = jacobians[b];
      std::fill(J, J + std::size_t(out_rows) * sb, 0.0);
      for (int i = 0; i < active; ++i)
        for (std::size_t k = 0; k < sb; ++k)
          if (long(c0 + k) >= i) J[std::size_t(i) * sb + k] = A(i, long(c0 + k));  // R is upper triangular
      c0 += sb;
    }
    return true;
  }

 private:
  std::unique_ptr<ElementAutoDiffCost> inner_;
  int rows_ = 0, cols_ = 0;
};

}  // namespace bguard::opt
