// bguard optimize: mesh optimisation that keeps every certificate (BG 2020
// Sec. 4, App. A-C; RBG 2022 Fig. 1 right for rational meshes), issue 12.
//
// Steps, one header each:
//   optimize/mesh_model.hpp       variables of the mesh, exact reconstruction, input checks
//   optimize/quadrature.hpp       App. B quadrature
//   optimize/conformal_energy.hpp App. C.1 E_conf, App. A.1 Jacobian
//   optimize/curve_pieces.hpp     curve edges = exact restrictions (sliding vertices)
//   optimize/certify.hpp          regularity certificate (the verifier's det J bound)
//   optimize/element_energy.hpp   per-element residuals, certified cost evaluation
//   optimize/geometric_ceres.hpp  geometric optimisation (Ceres, Levenberg-Marquardt)
//   optimize/newton_majorization.hpp  the paper's Newton with composite majorization (App. A)
//   optimize/half_edge_mesh.hpp   OpenMesh half-edge mesh with the nets as properties (Sec. 4.2)
//   optimize/element_nets.hpp     nets of new elements, their legality (certificate, E_limit)
//   optimize/split_edge.hpp, collapse_edge.hpp, flip_edge.hpp  the operators (App. C.2)
//   optimize/gradation.hpp        target lengths: uniform, adaptive with E_thres (App. C.3)
//   optimize/combinatorial.hpp    the Botsch-Kobbelt schedule alternating with the geometric phase
// Without a sizing option only the geometric phase runs (E_conf is scale
// invariant: it has no length to aim for).
#pragma once

#include <optional>
#include <string>

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "optimize/combinatorial.hpp"
#include "optimize/geometric_ceres.hpp"

namespace bguard::opt {

struct OptimizeOptions {
  std::optional<double> target_length;                 ///< --target-length L (> 0)
  std::optional<std::pair<double, double>> adaptive;   ///< --adaptive LMIN,LMAX (0 < LMIN <= LMAX)
  int iterations = 50;                                  ///< --iterations K (geometric solver iterations per phase)
  int remesh_iterations = 8;                            ///< --remesh-iterations R (App. C.2 iterations, with a sizing option)
  bool keep_straight = false;                           ///< --keep-straight
  bool progress = false;                                ///< --progress
  bool newton = false;                                  ///< --solver newton: BG App. A's Newton with composite majorization
};

/// The empty string if the options are valid, else the reason (a usage error).
std::string validate(const OptimizeOptions& o);

/// Quality of a mesh, the verifier's figures (verify/quality.hpp: sampled,
/// not certificates): min scaled Jacobian over elements and its median,
/// per-element max E_conf (mean and max over elements), and the objective's
/// own E_conf at the quadrature points (mean of per-element means, max).
struct QualityFigures {
  std::size_t elements = 0;
  double sj_min = 0, sj_median = 0;
  double econf_mean = 0, econf_max = 0;  ///< of the per-element maxima (verify's e_conf)
  double quad_econf_mean = 0, quad_econf_max = 0;
};

struct OptimizeStats {
  QualityFigures before, after;
  GeometricStats geometric;  ///< with remeshing: summed over its geometric phases
  bool remeshed = false;     ///< the combinatorial phase ran (a sizing option)
  RemeshStats remesh;
  std::size_t vertices_fixed = 0, vertices_free = 0, vertices_on_curve = 0, vertices_on_side = 0;
  std::size_t edges_curve = 0, edges_linear = 0, edges_free = 0, variables = 0;
  double ms_model = 0, ms_certify_input = 0, ms_geometric = 0, ms_combinatorial = 0, ms_output = 0, ms_quality = 0, ms_total = 0;
};

struct OptimizeResult {
  enum class Outcome { ok, invalid_input, failed };
  Outcome outcome = Outcome::failed;
  std::string reason;   ///< one line, naming triangle / edge / curve
  Mesh<Rational> mesh;  ///< the optimised mesh (float input: every number a double)
  OptimizeStats stats;
};

/// Optimises a certified mesh of `curves`. `doubles`: a float mesh (its
/// curve edges are nearest doubles; so are the output's). Refuses (invalid_input)
/// a mesh that does not belong to the curves, is not C0, has a degree that a
/// curve does not fit, or has an element that is not certified regular.
/// `quality`: compute the before/after figures (the verifier's sampling).
OptimizeResult optimize_mesh(const Mesh<Rational>& mesh, const CurveSet& curves, bool doubles,
                             const OptimizeOptions& opt, bool quality = true);

/// bguard-optimize-stats v1 (docs/formats.md).
std::string optimize_stats_json(const OptimizeResult& r, const OptimizeOptions& opt, const std::string& mesh_file,
                                const std::string& curves_file);

/// A mesh whose numbers are all doubles, as Mesh<double> (exact conversion).
Mesh<double> to_double_mesh(const Mesh<Rational>& m);

/// The quality figures of a mesh (the verifier's quality sampling).
QualityFigures quality_figures(const Mesh<Rational>& mesh);

}  // namespace bguard::opt
