// Which sides of which curves are meshed (BG Sec. 3.4, Remark "closed
// domain"): in closed mode the boundary curves are guarded on the domain side
// only (one-sided envelopes); every other curve on both sides. Decided
// exactly on the input curves (Rationals), independent of the backend.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/bezier.hpp"
#include "core/curve_set.hpp"
#include "core/rational_bezier.hpp"

namespace bguard {

/// Per curve: which sides get a guarding triangle.
struct CurveSides {
  bool left = true, right = true;
};

struct DomainSides {
  DomainMode mode = DomainMode::bbox;  ///< the mode used (auto resolved)
  std::vector<CurveSides> sides;       ///< one per input curve
  std::size_t loops = 0;               ///< closed mode: boundary loops found
  std::string error;                   ///< non-empty: closed mode impossible (names curves)
  long error_curve = -1;
};

/// `curves[k]` is input curve k restricted to its interval (exact).
/// For `requested` == auto: closed when the boundary curves form closed loops
/// (every boundary endpoint shared by exactly two boundary curve ends), else bbox.
/// For closed: loops are traced, oriented by their exact signed area and nested
/// by exact winding numbers (holes are loops inside an odd number of others);
/// interface and feature curves must lie inside the domain.
/// `rational` (optional): per curve its exact homogeneous restriction when the
/// curve is rational (the Poly is then only its control points); such loops
/// are oriented by an area enclosure and nested by winding numbers of the
/// rational curves themselves (core/loop_area.hpp).
DomainSides decide_domain_sides(const CurveSet& set, const std::vector<Poly<Rational>>& curves, DomainMode requested,
                                const std::vector<std::optional<HomogeneousCurve>>* rational = nullptr);

}  // namespace bguard
