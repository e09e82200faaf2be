// Regularity certificate of one element of the optimisation state (BG 2020
// Sec. 4 / App. C.1: "preservation of regularity is ensured by performing a
// (conservative) injectivity test on the Bézier triangles in the ... line
// search"). The test is the verifier's det J bound (verify/jacobian_bound.hpp,
// library bguard_jacobian): the Bernstein coefficients of det J (rational
// elements: of W^3 det J) all certainly positive. It is called on the exact
// net that would be written, never on an approximation, and the verifier's
// verdict (verify_mesh) is not consulted.
#pragma once

#include <cstddef>
#include <vector>

#include "optimize/mesh_model.hpp"

namespace bguard::opt {

struct CertifyStats {
  std::size_t calls = 0;          ///< elements certified or refused
  std::size_t filter_decided = 0;  ///< decided by the double-interval stage on the net's enclosures
  std::size_t exact_decided = 0;  ///< by the verifier's fixed-point / exact stages
  std::size_t refused = 0;        ///< not certified regular (irregular, undecided, or an edge running backwards)
  std::size_t enclosure_undecided = 0, interval_filter_undecided = 0;  ///< fast path fell back to the exact net
  std::vector<std::size_t> refused_triangles;  ///< every refusal's triangle, in order
};

/// Subdivisions the exact stage may spend per element before "undecided"
/// (= refused: conservative). Small: a state that needs many is one a step
/// should not go to anyway.
inline constexpr std::size_t kCertifySubdivisions = 64;

/// True iff triangle t of the state `values` is certified regular.
/// `lower_bound` (optional): the certified lower bound of det J.
/// `cache` (optional): enclosures of the input numbers, so that the first
/// stage runs on intervals without building the rational net
/// (optimize/enclosure_net.hpp); the exact net is built only when it is undecided.
class EnclosureCache;
bool certify_element(const MeshModel& m, std::size_t t, const MeshModel::BlockValues& values, CertifyStats& stats,
                     double* lower_bound = nullptr, const EnclosureCache* cache = nullptr);

/// True iff a standalone control net (layout of core/mesh.hpp; `w` empty for
/// polynomial nets) is certified regular: the same two stages as
/// certify_element() on a net an operator proposes (BG Sec. 4.2: a collapse
/// or flip is legal only if its new maps are certified regular).
bool certify_net(int n, const std::vector<Vec2<Rational>>& p, const std::vector<Rational>& w, CertifyStats& stats);

/// True iff every triangle of the state `values` is certified regular
/// (a solver's final state, certified as a whole before it is kept).
/// `cache`: the solver's enclosures, so that the interval filter decides
/// first, as for each candidate (certify_element).
bool certify_all(const MeshModel& m, const MeshModel::BlockValues& values, CertifyStats& stats,
                 const EnclosureCache* cache = nullptr);

}  // namespace bguard::opt
