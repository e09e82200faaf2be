// Element quality in doubles, for histograms and reports (issue 3, item 5).
// Not a certificate: nothing here decides validity.
//
// Definitions (J_tau = J_phi J_psi, BG 2020 App. A.1: phi is the Bézier map on
// the unit right triangle R, psi the affine map from the equilateral reference
// triangle, J_psi = [[1, -1/sqrt3], [0, 2/sqrt3]]):
//  * E_conf(x) = tr(J_tau^T J_tau) / det J_tau (BG 2020 App. C.1, Eq. (2),
//    Hormann & Greiner's MIPS energy; 2 for an equilateral element). Reported per
//    element as the maximum over the sample points (+inf if det J_tau <= 0 at one).
//  * scaled Jacobian: min det J / max det J over the element, the measure of
//    high-order meshing that RBG 2022 Sec. 6 reports ("scaled Jacobian", after
//    Engvall & Evans / Johnen et al.); 1 for an affine element, <= 0 if invalid.
// Both are evaluated at the barycentric grid points (i, j, k)/s, i+j+k = s,
// s = max(2n, 6), in double arithmetic (polynomial: exact net rounded to double;
// rational: det J from the quotient rule).
//  * regular_in_double: the element with every control point (and weight)
//    rounded to the nearest double is still certified regular by the exact
//    certificate (jacobian_bound). This is the "degenerate in double" count of
//    BG 2020 Sec. 5.6 (the mu table), in negated form.
#pragma once

#include "core/mesh.hpp"
#include "verify/jacobian_bound.hpp"

namespace bguard::verify {

struct ElementQuality {
  double min_scaled_jacobian = 0;
  double max_conformal_distortion = 0;  ///< E_conf, >= 2
  bool regular_in_double = false;
  ElementStatus rounded_status = ElementStatus::undecided;
};

/// `exact_status` is the element's exact certificate; when every number of the
/// element is already a double, the rounded element is the element itself.
ElementQuality element_quality(const Mesh<Rational>& mesh, std::size_t t, ElementStatus exact_status,
                               const JacobianBoundOptions& opt);

}  // namespace bguard::verify
