// The paper's solver for the same objective (BG 2020 Sec. 4.1, App. A):
// global Newton steps on the sum over elements of the App. B samples of
// E_conf - 2 (plus bguard's det J uniformity term, optimize/element_energy.hpp),
// with a positive semi-definite Hessian from composite majorization
// [Shtengel et al. 2017, Eq. (9)]: E_conf = h(g), h(u, v) = u^2 / v convex,
// g = (||J_tau||, det J_tau) = g+ + g- with
//   g+ = (||J||, ((J00 + J11)^2 + (J01 - J10)^2) / 4)   convex,
//   g- = (0, -((J00 - J11)^2 + (J01 + J10)^2) / 4)      concave,
// H = Dg^T Hess(h) Dg + (dh/du) Hess(g+_u) + (dh/dv) Hess(g-_v)  (dh/du > 0 > dh/dv).
// J is linear in the control points (weights are fixed), so this is the
// Hessian of a convex majorizer in them; for a sliding vertex's t the map to
// J is nonlinear and its second derivative is dropped (Gauss-Newton), which
// keeps H positive semi-definite. The uniformity term is Gauss-Newton on its
// residuals. Line search (App. C.1): from the full step, halved until the
// objective decreases (Armijo) and every element of the candidate is
// certified regular (optimize/certify.hpp). Eigen's sparse LDL^T solves.
#pragma once

#include "optimize/geometric_ceres.hpp"

namespace bguard::opt {

GeometricStats optimize_geometry_newton(MeshModel& model, const GeometricOptions& opt);

}  // namespace bguard::opt
