// Filled outlines (SVG shapes, font glyphs) turned into bguard curves
// (docs/formats.md, "Imported curves").
//
// An importer (core/svg_import, core/font_import) produces shapes: subpaths
// of exact Bézier segments (polynomial or rational), each shape with its fill
// rule. outline_to_curves() decides exactly which closed loops bound the
// filled region, so that the closed domain of the written file (boundary
// loops, nested loops are holes: BG Sec. 3.4, Remark "closed domain") is the
// region the file fills:
//   * the winding number of each shape is constant off its loops; for a loop
//     L and a point v of L, the windings just outside L are the winding
//     numbers of v around the other loops, and just inside L the same plus
//     L's orientation for L's own shape;
//   * a side is filled when some shape's fill rule fills its winding there
//     (the union of the shapes, as painting them draws);
//   * a loop whose two sides differ is `boundary`, one with both sides filled
//     is `interface` (it lies inside the domain), one with neither side filled
//     is left out and reported.
// This needs loops that do not cross (BG Sec. 3.1 (c) for the written curves):
// crossing or touching loops are reported (the clean-up's union is the repair)
// and the roles then are those of the first vertices, named as such.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/bezier.hpp"
#include "core/curve_set.hpp"
#include "core/rational.hpp"

namespace bguard {

enum class FillRule { nonzero, evenodd };
const char* to_string(FillRule r);

/// One segment: control points and, for a rational segment, one positive
/// weight per control point (empty: polynomial).
struct OutlineSegment {
  Poly<Rational> poles;
  std::vector<Rational> weights;
};

struct Subpath {
  std::vector<OutlineSegment> segments;
  bool closed = false;  ///< closed explicitly (SVG "Z", every font contour)
};

struct Shape {
  std::string element;  ///< names the source in messages: "path#leaf (line 12)", "glyph 'a'"
  FillRule rule = FillRule::nonzero;
  std::vector<Subpath> subpaths;
};

/// Reported features: kind -> how often and where first (an element label).
/// `warning` kinds mean part of the drawing is not in the curves (a stroke, a
/// skipped element); `info` kinds are exact readings worth knowing (implicit
/// closing segments, dropped point-like segments, documented approximations).
struct ImportNotes {
  struct Entry {
    bool warning = false;
    std::size_t count = 0;
    std::string first;
  };
  std::map<std::string, Entry> kinds;
  void add(const std::string& kind, const std::string& where, bool warning);
  /// Adds every kind of `other` (counts summed; the first place kept if this had one).
  void merge(const ImportNotes& other);
  bool has_warnings() const;
  /// One line per kind: "<count> x <kind> (first: <where>)", warnings first.
  std::vector<std::string> lines() const;
};

enum class ImportAs {
  fill,   ///< the filled region: closed loops with roles from the fill rules, domain closed
  curves  ///< every segment as drawn (open subpaths stay open), domain bbox
};

struct ImportedLoop {
  std::size_t shape = 0, subpath = 0;
  std::size_t first_curve = 0, curves = 0;  ///< positions in the written set (when kept)
  int orientation = 0;                      ///< +1 counter-clockwise, -1 clockwise, 0 undecided
  bool filled_inside = false, filled_outside = false;
  std::string role;                         ///< "boundary", "interface" or "dropped: <reason>"
};

struct ImportResult {
  CurveSet set;
  ImportNotes notes;
  std::vector<ImportedLoop> loops;
  std::size_t shapes = 0, segments = 0, rational_segments = 0;
  /// The BG Sec. 3.1 check of the written curves, by kind (irregular,
  /// zero_angle_corner, intersection), each with its first message: what the
  /// mesher would refuse, and why.
  std::map<std::string, std::size_t> check_counts;
  std::vector<std::string> check_messages;
  bool checked = false;
};

struct OutlineOptions {
  ImportAs as = ImportAs::fill;
  bool run_input_checks = true;  ///< fill in check_counts/check_messages
};

/// Builds the curve set (header comment). `source` names the input file.
/// Throws InputError when nothing is left to write.
ImportResult outline_to_curves(const std::vector<Shape>& shapes, const std::string& source,
                               const OutlineOptions& opt = {});

/// The import report as JSON text (`bguard import --log`): counts, notes,
/// loops with roles, the Sec. 3.1 check summary.
std::string import_log_json(const ImportResult& r, const std::string& source);

/// Exact winding number of q around the closed chain of (possibly rational)
/// segments, each in traversal direction; q must not lie on the chain.
/// Returns false when subdivision could not separate q from the chain within
/// `max_depth` bisections (q on or extremely close to it).
bool winding_number(const Vec2<Rational>& q, const std::vector<OutlineSegment>& chain, int& w, int max_depth = 64);

/// Orientation of a closed chain from the sign of its enclosed area (exact
/// for polynomial segments; a rational segment's area beyond its chord is
/// bounded by its control hull and refined by bisection): +1, -1, or 0 when
/// the area is zero or undecided after `max_rounds` refinements.
int orientation(const std::vector<OutlineSegment>& chain, int max_rounds = 24);

}  // namespace bguard
