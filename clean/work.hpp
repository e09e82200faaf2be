// The clean-up's working state (bguard clean, docs/cli.md "Clean-up"): the
// curves as pieces that steps replace, the loops of the input for the union
// (step 5), and the log of every change.
//
// A step never edits a piece in place: it retires the piece and names the
// oriented pieces that replace it (none when it is dropped). Every input
// curve therefore maps to a chain of live pieces (expand()), and every input
// loop stays a closed chain of live pieces, which the union's winding numbers
// (BG Sec. 3.4, Remark "closed domain") are computed on.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/curve_set.hpp"
#include "core/input_checks.hpp"
#include "core/outline.hpp"
#include "core/rational_bezier.hpp"

namespace bguard::clean {

/// One piece of a curve, in a given direction.
struct OrientedPiece {
  std::size_t piece = 0;
  bool reversed = false;
};

struct Piece {
  InputCurve curve;      ///< as written (an unchanged input curve keeps its crop and weights)
  long source = -1;      ///< the input curve it comes from (0-based file position)
  bool alive = true;
  bool changed = false;  ///< differs from its input curve
  std::vector<OrientedPiece> replaced_by;  ///< when retired: its replacement in its direction
};

/// One logged change (docs/formats.md, "bguard-clean-log").
struct Change {
  std::string step;  ///< degenerate, irregular, duplicate, intersection, zero_angle, union, certify
  std::string kind;  ///< e.g. point_curve_dropped, split_exact, rejected
  long curve = -1;   ///< input curve (0-based position)
  std::string id;    ///< its id
  std::string piece; ///< the piece's own id when it is not the input curve itself (a split piece)
  long other = -1;   ///< the other input curve of a pair, or -1
  std::string other_id;
  std::string reason;
  std::optional<double> displacement;  ///< an upper bound of the geometric change (Hausdorff), when not exact
  bool rejected = false;               ///< the curve (or part of it) is not in the output
};

/// A closed chain of input curves (each in its file direction), one loop of a
/// filled shape.
struct InputLoop {
  std::vector<std::size_t> curves;
  std::size_t shape = 0;
};

/// An SVG's filled shapes as clean-up input, in the fill mode of `bguard
/// import svg` (docs/formats.md, "SVG"): the curves (not checked yet: the
/// clean-up's output is), one loop per imported closed subpath (shapes
/// that imported no curve have none), each shape's fill rule, and the
/// import's notes (what was not read, e.g. strokes). Bad files throw
/// InputError as read_svg_shapes() does.
struct SvgCleanInput {
  CurveSet set;
  std::vector<InputLoop> loops;
  std::vector<FillRule> rules;
  ImportNotes notes;
};
SvgCleanInput read_svg_for_clean(const std::string& path);

/// What the clean-up does with rational curves (weights not all equal, e.g.
/// SVG arcs, docs/formats.md "Arcs as rational quadratics"): keep them (the
/// RBG constructions mesh them exactly) or replace them by polynomial cubic
/// chains within the tolerance, with a proven bound (BG Sec. 5.3 "approximated
/// occasional rational curves by polynomial curves"; clean/approximate_rational.hpp).
enum class RationalMode { keep, approximate };

/// How the clean-up writes its output's control points (step 6,
/// clean/double_coordinates.hpp): as the nearest doubles when the rounded set
/// still passes the exact BG Sec. 3.1 check (the default: what the float
/// backend reads, and short numbers for the exact one), or as the exact
/// rationals of the input and of the steps.
enum class CoordinateMode { nearest_double, exact };

struct CleanOptions {
  /// Geometric changes (chords over irregular parameters and zero-angle
  /// corners, the snap of certified rounding at crossings) are at most this
  /// times the size (larger side of the bounding box) of the input.
  double relative_tolerance = 1.0 / (1 << 20);
  int intersection_rounds = 6;   ///< check + split rounds of step 3
  std::size_t max_pair_tests = 200000;  ///< crossing search budget per pair of pieces
  RationalMode rational = RationalMode::keep;
  /// Bisection depth cap of the approximation (RationalMode::approximate):
  /// a curve whose pieces of parameter length 2^-cap still miss the
  /// tolerance is rejected (logged).
  int approximation_max_depth = 30;
  CoordinateMode coordinates = CoordinateMode::nearest_double;
};

struct Work {
  CurveSet set;                   ///< the input (source, format, domain, curves)
  std::vector<Piece> pieces;      ///< the first set.curves.size() are the input curves
  std::vector<Change> log;
  std::vector<InputLoop> loops;   ///< closed loops of the input, for the union
  std::vector<FillRule> shape_rules;
  CleanOptions opt;
  double size = 1;                ///< larger side of the input's control-point bounding box (> 0)
  /// Curve pairs already proven clean by an earlier check of this clean-up:
  /// every step re-checks the whole set, and most pairs are unchanged
  /// (InputCheckCache; the answers are those of an uncached check).
  std::shared_ptr<InputCheckCache> check_cache = std::make_shared<InputCheckCache>();

  explicit Work(CurveSet input, CleanOptions o = {});

  /// Adds a new piece (changed, alive) and returns its index.
  std::size_t add(InputCurve c, long source);
  /// Retires piece k; `by` replaces it in its own direction.
  void replace(std::size_t k, std::vector<OrientedPiece> by);
  /// The live pieces a piece stands for now, in its direction (reversed: backwards).
  std::vector<OrientedPiece> expand(std::size_t k, bool reversed = false) const;
  /// Live pieces in output order: input curves in file order, each expanded,
  /// a piece at its first occurrence.
  std::vector<std::size_t> live() const;
  /// The live pieces as a curve set (same meta as the input), and which piece each is.
  CurveSet current(std::vector<std::size_t>* which = nullptr) const;
  void note(const Change& c) { log.push_back(c); }
  /// A change record naming piece k's input curve.
  Change change(const std::string& step, const std::string& kind, std::size_t k, const std::string& reason) const;
  /// The absolute tolerance: relative_tolerance * size.
  Rational tolerance() const;
  /// The exact BG Sec. 3.1 check of s with every violation (up to 100,000),
  /// through check_cache; `pairs_with_first` as in InputCheckOptions.
  InputCheckResult check(const CurveSet& s, std::size_t pairs_with_first = 0) const;
};

/// "curve 3 (id "x")" for messages.
std::string curve_label(const Work& w, std::size_t piece);

}  // namespace bguard::clean
