// Quadrature on the reference triangle (BG 2020 App. B).
//
// App. B integrates E_conf per element as A_t sum_i w_i E_conf(t, xi_i) with a
// Witherden-Vincent rule. bguard uses a rule of the same role that it computes
// itself rather than tabulating: the collapsed (Stroud conical) product of two
// k-point Gauss-Legendre rules, mapped to the triangle by the Duffy transform
//   (s, r) in [0,1]^2 -> (u, v) = (s, (1 - s) r),  du dv = (1 - s) ds dr,
// exact for polynomials of total degree <= 2k - 2. Its points lie strictly
// inside the triangle (never on a corner where det J may vanish in the limit).
// Weights are relative (they sum to 1), so every element counts equally
// (A_t = 1 per element; with the image area as A_t the product E_conf det J =
// tr(J^T J) would lose E_conf's barrier against degenerate elements).
#pragma once

#include <cstdlib>
#include <vector>

namespace bguard::opt {

struct QuadraturePoint {
  double la = 0, lb = 0, lc = 0;  ///< barycentric (u = lb, v = lc; BG App. A.1)
  double weight = 0;              ///< relative weight, sum 1
};

/// k-point Gauss-Legendre nodes and weights on [0, 1] (Newton on P_k from
/// Chebyshev guesses, to double precision). k >= 1.
void gauss_legendre_01(int k, std::vector<double>& nodes, std::vector<double>& weights);

/// A rule exact to total degree >= `degree` (k = ceil((degree + 2) / 2)).
std::vector<QuadraturePoint> triangle_rule(int degree);

/// The sample points of the objective for degree-n elements: the rule above,
/// exact to degree 2n (the numerator tr(J^T J) has degree 2n - 2 on
/// polynomial meshes), weights summing to 1, and the lattice points
/// (i, j, k) / n (corners and edges included), weights summing to
/// `lattice_weight`. Why the lattice (docs/design.md): the integral alone is
/// blind at an element's corners and edges, where det J -> 0 at a point is an
/// integrable singularity of E_conf; measured on a C instance (10 curves,
/// 116 cubic elements) the quadrature-only objective fell while the
/// verifier's sampled max E_conf rose from 2.6e3 to 2.9e7.
std::vector<QuadraturePoint> energy_rule(int n, double lattice_weight);

}  // namespace bguard::opt
