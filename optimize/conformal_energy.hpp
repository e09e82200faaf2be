// The conformal distortion E_conf of a Bézier (or rational Bézier) triangle
// at a point (BG 2020 App. C.1 Eq. (2), Hormann & Greiner's MIPS energy):
//   E_conf = tr(J_tau^T J_tau) / det J_tau,   J_tau = J_phi J_psi,
// J_phi the Jacobian of the Bézier map on the unit right triangle R
// (u = lb, v = lc), J_psi = [[1, -1/sqrt3], [0, 2/sqrt3]] the affine map from
// the equilateral reference triangle (App. A.1). E_conf = 2 exactly for an
// equilateral linear element, and is scale and rotation invariant. Rational
// elements (RBG 2022 Def. 2): x = X / W, so x_u = (X_u W - X W_u) / W^2.
//
// Templated on the number type so that Ceres' automatic differentiation
// (Jets) and plain doubles run the same code; the Bernstein basis and its
// derivatives at the quadrature points are tabulated once (doubles).
#pragma once

#include <cmath>
#include <vector>

#include "core/mesh.hpp"
#include "optimize/quadrature.hpp"

namespace bguard::opt {

/// B_q, dB_q/du, dB_q/dv of every control point q of a degree-n triangle at
/// each point of a rule (layout of core/mesh.hpp).
struct BasisTable {
  int n = 1;
  std::vector<QuadraturePoint> rule;
  std::vector<double> b, bu, bv;  ///< [point * per + q]
  std::size_t per = 0;
  double total_weight = 0;        ///< sum of the rule's weights
};

BasisTable basis_table(int n, const std::vector<QuadraturePoint>& rule);

/// E_conf of J_phi = [[xu, xv], [yu, yv]]; `det_phi` receives det J_phi.
template <class T>
T conformal_distortion(const T& xu, const T& xv, const T& yu, const T& yv, T* det_phi) {
  static const double s3 = std::sqrt(3.0);
  // J_tau = J_phi J_psi: first column (xu, yu), second (2 xv - xu, 2 yv - yu) / sqrt3.
  const T c1x = (2.0 * xv - xu) / s3, c1y = (2.0 * yv - yu) / s3;
  const T det = xu * yv - xv * yu;
  *det_phi = det;
  const T tr = xu * xu + yu * yu + c1x * c1x + c1y * c1y;
  return tr / (det * (2.0 / s3));  // det J_tau = det J_phi det J_psi, det J_psi = 2 / sqrt3
}

/// J_phi = [[xu, xv], [yu, yv]] at sample point k of a net (wt: weights or nullptr).
template <class T>
void jacobian_at(const BasisTable& B, std::size_t k, const T* x, const T* y, const T* wt, T& xu, T& xv, T& yu, T& yv);

/// E_conf at quadrature point k of a net: x, y the control points, wt the
/// weights (nullptr: polynomial). Returns false where det J_phi is not > 0
/// there (the element is not regular at that point, or NaN).
template <class T>
bool energy_at(const BasisTable& B, std::size_t k, const T* x, const T* y, const T* wt, T* e, T* det_out = nullptr) {
  T xu, xv, yu, yv;
  jacobian_at(B, k, x, y, wt, xu, xv, yu, yv);
  T det;
  *e = conformal_distortion(xu, xv, yu, yv, &det);
  if (det_out) *det_out = det;
  return det > 0.0;
}

template <class T>
void jacobian_at(const BasisTable& B, std::size_t k, const T* x, const T* y, const T* wt, T& xu_, T& xv_, T& yu_, T& yv_) {
  const double* b = &B.b[k * B.per];
  const double* bu = &B.bu[k * B.per];
  const double* bv = &B.bv[k * B.per];
  T xu(0.0), xv(0.0), yu(0.0), yv(0.0);
  if (!wt) {
    for (std::size_t q = 0; q < B.per; ++q) {
      xu += bu[q] * x[q];
      xv += bv[q] * x[q];
      yu += bu[q] * y[q];
      yv += bv[q] * y[q];
    }
  } else {
    T X(0.0), Y(0.0), W(0.0), Xu(0.0), Xv(0.0), Yu(0.0), Yv(0.0), Wu(0.0), Wv(0.0);
    for (std::size_t q = 0; q < B.per; ++q) {
      const T& wq = wt[q];
      const T wx = wq * x[q], wy = wq * y[q];
      X += b[q] * wx; Y += b[q] * wy; W += b[q] * wq;
      Xu += bu[q] * wx; Yu += bu[q] * wy; Wu += bu[q] * wq;
      Xv += bv[q] * wx; Yv += bv[q] * wy; Wv += bv[q] * wq;
    }
    const T w2 = W * W;
    xu = (Xu * W - X * Wu) / w2;
    xv = (Xv * W - X * Wv) / w2;
    yu = (Yu * W - Y * Wu) / w2;
    yv = (Yv * W - Y * Wv) / w2;
  }
  xu_ = xu, xv_ = xv, yu_ = yu, yv_ = yv;
}

}  // namespace bguard::opt
