// The input data model: a set of domain curves (Sec. 3.1) with roles.
//
// Every number is an exact Rational. Weights are carried from day one so that
// the rational constructions (RBG, a later backend) need no redesign; the
// polynomial pipeline refuses curves with non-unit weights.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

/// What a curve is to the domain (BG Fig. 17).
/// boundary: part of the domain boundary (one-sided envelope in closed mode);
/// interface: separates two regions inside the domain; feature: a curve inside
/// a region that the mesh must interpolate (may dangle).
enum class CurveRole { boundary, interface, feature };

/// How the region to mesh is chosen (Sec. 3.4, Remark "closed domain").
/// bbox: a bounding rectangle around all envelopes; closed: the region
/// enclosed by the boundary curves; auto: closed when the boundary curves
/// form closed loops, bbox otherwise.
enum class DomainMode { auto_detect, closed, bbox };

const char* to_string(CurveRole r);
const char* to_string(DomainMode m);
/// The inverse of to_string: "auto", "closed" or "bbox"; nullopt otherwise.
std::optional<DomainMode> parse_domain_mode(std::string_view text);

struct InputCurve {
  std::string id;                ///< the file's curve_id / id, or the position if none
  CurveRole role = CurveRole::boundary;
  std::vector<Vec2<Rational>> poles;  ///< n+1 control points, n >= 1
  std::vector<Rational> weights;      ///< empty (polynomial) or n+1 positive weights
  Rational t_start = 0, t_end = 1;    ///< parameter interval used ("paras" crop)

  std::size_t degree() const { return poles.empty() ? 0 : poles.size() - 1; }
  /// True iff no weights or all weights equal (then the curve is polynomial).
  bool is_polynomial() const;
};

struct CurveSet {
  std::string source;                 ///< file it was read from (for messages)
  std::string format;                 ///< "authors" or "bguard-curves"
  DomainMode domain = DomainMode::auto_detect;  ///< as requested by the file
  std::vector<InputCurve> curves;
  std::size_t max_degree() const;
};

}  // namespace bguard
