// Geometric optimisation (BG 2020 Sec. 4.1, App. C.1) with Ceres: the sum
// over elements of the App. B quadrature of E_conf - 2, as a nonlinear least
// squares problem over every free control point, sliding vertex parameter t
// and side coordinate (optimize/mesh_model.hpp), minimised by Ceres'
// Levenberg-Marquardt trust region (a second-order method on the
// Gauss-Newton Hessian, positive semi-definite by construction). Every
// candidate state is evaluated with certification (optimize/element_energy.hpp):
// a candidate with an element that is not certified regular fails its cost
// evaluation, which Ceres treats as an invalid step (rejected, radius
// shrunk), so every accepted state is certified.
#pragma once

#include <string>

#include "optimize/certify.hpp"
#include "optimize/mesh_model.hpp"

namespace bguard::opt {

struct GeometricOptions {
  int iterations = 50;                ///< Ceres iterations (--iterations)
  double function_tolerance = 1e-9;   ///< relative decrease of the objective that ends the solve
  bool progress = false;              ///< one line per iteration on stderr
  /// Evaluate the objective before / after (GeometricStats): a pass over all
  /// elements each, for the stats only; the remeshing reports the first
  /// phase's start and the last phase's end and skips the others.
  bool objective_before = true, objective_after = true;
};

struct GeometricStats {
  int iterations = 0;
  int rounds = 0;                 ///< solves (elements refused twice in a round are held fixed in the next)
  std::size_t frozen_elements = 0;
  int accepted_steps = 0;
  int rejected_irregular = 0;   ///< steps refused because an element could not be certified regular
  int rejected_other = 0;       ///< steps refused for no decrease
  double objective_before = 0, objective_after = 0;  ///< energy_figures().objective
  double ms = 0;
  std::string termination;
  CertifyStats certify;
  bool reverted = false;        ///< the final state failed re-certification: input kept (never expected)
};

/// Optimises the model's blocks in place; the final state is re-certified
/// element by element (and reverted to the input if that ever fails).
GeometricStats optimize_geometry_ceres(MeshModel& model, const GeometricOptions& opt);

/// The objective (the sum of the squared residuals: E_conf - 2 and the det J
/// uniformity term at the sample points) and per-element E_conf figures at
/// the sample points (doubles, no certification): mean of the per-element
/// means, max over points.
struct EnergyFigures {
  double objective = 0, mean = 0, max = 0;
  std::size_t elements = 0;
};
EnergyFigures energy_figures(const MeshModel& model);

}  // namespace bguard::opt
