// Combinatorial optimisation (BG 2020 Sec. 4.2, App. C.2) alternating with
// geometric optimisation (App. C.1), in the Botsch-Kobbelt schedule
// [Botsch & Kobbelt 2004; Kobbelt et al. 2000]. One iteration:
//   (1) split long edges, (2) collapse short edges, (3) flip edges toward
//   the optimal valences (optimize/split_edge.hpp, collapse_edge.hpp,
//   flip_edge.hpp, on the OpenMesh half-edge mesh of half_edge_mesh.hpp);
//   then the geometric optimisation of E_conf (geometric_ceres.hpp or
//   newton_majorization.hpp) on the new mesh;
//   then the target lengths are updated (gradation.hpp) and E_limit halved.
// E_limit (App. C.2 "Monotonicity") starts at the initial mesh's max E_conf
// and is E_thres of App. C.3 (Sec. 4.3 uses "the above dynamic threshold" as
// the bound), so it is clamped at 4 like E_thres.
// Not done: App. C.2's local optimisation of E_conf per operator region (a
// speed-up the paper mentions); the global geometric phase follows every
// iteration instead.
#pragma once

#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "optimize/element_nets.hpp"
#include "optimize/geometric_ceres.hpp"
#include "optimize/gradation.hpp"

namespace bguard::opt {

struct RemeshOptions {
  SizingField sizing;
  int iterations = 8;            ///< combinatorial iterations (--remesh-iterations)
  GeometricOptions geometric;    ///< per iteration; iterations 0: no geometric phase
  bool newton = false;
  bool keep_straight = false;
  bool doubles = false;
  bool progress = false;
};

struct RemeshIteration {
  OperatorCounts split, collapse, flip;
  std::size_t elements = 0;
  double e_limit = 0, e_thres = 0;
  double ms_combinatorial = 0, ms_geometric = 0;
};

struct RemeshStats {
  std::vector<RemeshIteration> iterations;
  OperatorCounts split, collapse, flip;
  GeometricStats geometric;  ///< summed over the iterations' geometric phases (objective: first phase's start, last phase's end)
  CertifyStats certify;      ///< the operators' certificates
  double e_limit_start = 0;
  double ms_combinatorial = 0, ms_geometric = 0;
};

struct RemeshResult {
  bool ok = false;
  std::string reason;
  Mesh<Rational> mesh;
  RemeshStats stats;
};

/// Remeshes a certified mesh of `curves` (the caller has certified it).
RemeshResult remesh(const Mesh<Rational>& mesh, const CurveSet& curves, const RemeshOptions& opt);

}  // namespace bguard::opt
