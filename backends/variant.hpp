// A run's variant as one value: (construction, numeric backend, mu, options).
// The command line, the harness task key, the worker request and the result
// rows all carry this value, so a new construction or option touches this
// registry only (after CGAL's traits: a Construction concept layered over the
// numeric Backend concept of backend_concept.hpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/rational.hpp"

namespace bguard {

/// The element constructions (docs/design.md maps each to its file).
///   bg             BG 2020 Sec. 3.3 (polynomial curves only)
///   rbg            RBG 2022 Sec. 3.3: second row in the common intersection of all cones
///   rbg_conepair   RBG App. A: individual cone-pair intersections (Fig. 15)
///   rbg_visibility RBG App. A: visibility cones and trimmed segments
/// automatic resolves per input: bg when every curve is polynomial, rbg otherwise.
enum class ConstructionId { automatic, bg, rbg, rbg_conepair, rbg_visibility };

/// The point o of RBG Def. 5 relative to which the auxiliary points
/// p'_i = (1 - w_i) o + w_i p_i are taken (RBG Fig. 7): the chord midpoint
/// (default, Sec. 5), p_0, the midpoint moved by w or w/2 away from the guarded
/// side (w = the piece's width). Ignored by bg.
enum class OPoint { midpoint, p0, below_w, below_half_w };

const char* to_string(ConstructionId c);  ///< "auto", "bg", "rbg", "rbg-conepair", "rbg-visibility"
const char* to_string(OPoint o);          ///< "midpoint", "p0", "below-w", "below-half-w"
std::optional<ConstructionId> parse_construction(std::string_view text);
std::optional<OPoint> parse_o_point(std::string_view text);
/// The registered construction names (without "auto"), in registry order.
const std::vector<std::string>& construction_names();
/// "bg, rbg, rbg-conepair, rbg-visibility" (for messages).
std::string construction_list();
/// "midpoint, p0, below-w, below-half-w" (for messages).
std::string o_point_list();
/// True for the RBG constructions (they accept rational curves).
inline bool is_rational_construction(ConstructionId c) {
  return c == ConstructionId::rbg || c == ConstructionId::rbg_conepair || c == ConstructionId::rbg_visibility;
}

/// How step (3) of BG Sec. 3.4 triangulates the straight region: the
/// constrained Delaunay triangulation of the envelope vertices alone
/// ("plain", the paper's step and the default), or that triangulation
/// refined by Delaunay refinement ("cdt:ANGLE,SIZE": every straight triangle
/// gets a smallest angle >= ANGLE degrees and edges <= SIZE, except where a
/// guard edge blocks the refinement; guard edges are never split, the
/// bounding rectangle may be; backends/triangulate_domain.hpp, issue 12).
struct Step3Option {
  bool refine = false;
  std::string angle = "20.7";  ///< degrees as written, 0 < ANGLE <= 30 (CGAL's default bound B = 1/8 is 20.7 deg)
  std::string size = "0";      ///< longest edge allowed as written (input units); 0: no size criterion
  double angle_degrees() const;  ///< the angle as a double
  Rational size_value() const;   ///< the size, exactly (parse_decimal)
  std::string text() const;      ///< "plain" or "cdt:ANGLE,SIZE" (canonical: parse_step3(text()) is the same value)
  bool operator==(const Step3Option&) const = default;
};

/// Parses "plain", "cdt", "cdt:ANGLE" or "cdt:ANGLE,SIZE" (ANGLE in degrees,
/// 0 < ANGLE <= 30; SIZE >= 0, decimal or p/q). nullopt on anything else,
/// with *why (if given) saying what is wrong.
std::optional<Step3Option> parse_step3(std::string_view text, std::string* why = nullptr);

/// One run's variant. `name()` is the composed name used in keys, rows and
/// reports: "construction/backend", plus "+o=..." when o is not the default
/// and "+step3=cdt:ANGLE,SIZE" when step (3) refines, e.g.
/// "rbg-visibility/exact", "rbg/float+o=p0", "bg/float+step3=cdt:20.7,0".
struct Variant {
  ConstructionId construction = ConstructionId::automatic;
  std::string backend = "exact";
  std::string mu = "1e-2";  ///< as written on the command line; keys use it verbatim
  OPoint o_point = OPoint::midpoint;
  Step3Option step3;        ///< default plain: keys and names of plain runs are unchanged

  std::string name() const;
};

/// Parses a composed name "construction/backend[+o=POINT][+step3=SPEC]"; a bare backend
/// name ("exact") means "auto/exact". nullopt when a part is unknown.
std::optional<Variant> parse_variant_name(std::string_view text);

}  // namespace bguard
