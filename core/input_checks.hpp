// Exact checks of the three input assumptions of Bézier Guarding (BG 2020,
// Sec. 3.1) on a CurveSet:
//   (a) regular:     c'(t) != 0 for all t in [0,1];
//   (b) no zero-angle corner at coincident curve endpoints;
//   (c) no intersection except at curve endpoints (also no self-intersection).
//
// Every curve is used restricted to [t_start, t_end]. Curves may be rational
// (positive weights); all geometry is done in homogeneous coordinates, with the
// polynomial case as the fast path. Every decision is exact: predicates are
// evaluated with interval arithmetic (CGAL::Interval_nt) first and re-evaluated
// with mpq_class only when the intervals cannot decide (counted in the stats).
// Pair tests of exact pieces have a second filter in the pieces' own frame
// (their exact points minus a nearby double point): deep in a subdivision
// the absolute intervals are wider than the pieces, the local ones are not.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/curve_set.hpp"

namespace bguard {

enum class ViolationKind { irregular, zero_angle_corner, intersection };

const char* to_string(ViolationKind k);

struct Violation {
  ViolationKind kind;
  long curve_a = -1, curve_b = -1;  ///< 0-based file positions; curve_b = -1 for (a), == curve_a for self-intersection
  std::string where;                 ///< "at t = 1/3 (x = 0.5, y = 0.25)", "near (0.5, 0.25)", "at shared endpoint (1, 0)"
  std::string message;               ///< full sentence naming curve ids and reason
  bool certified = true;             ///< false for "(could not certify separation)": a budget ran out (see options)
};

/// A memo of curve pairs proven free of (c) violations, for repeated checks of
/// sets that share most of their curves (the clean-up checks its whole set
/// after every round of repairs; BG Sec. 3.1's checks are the expensive part).
/// A pair is recorded by the exact data of both curves (poles, weights,
/// parameter range, in check order) and the generic give-up size, which are
/// all its pair test depends on (vertex tags and zero-angle corners of the two
/// are decided from those curves alone): a later check skips it because it
/// would come to the same answer, so results are those of an uncached check
/// (only InputCheckStats count less). Only a check that ran to completion
/// (fewer than max_violations found) records pairs, and only pairs that
/// reported nothing. Bound to the budgets of its first use (cleared when they
/// differ). Not thread-safe.
class InputCheckCache {
 public:
  InputCheckCache();
  ~InputCheckCache();
  InputCheckCache(const InputCheckCache&) = delete;
  InputCheckCache& operator=(const InputCheckCache&) = delete;
  struct Impl;
  std::unique_ptr<Impl> impl;
};

/// Budgets. Every budget that runs out produces a violation (never a silent pass):
/// the check is a certificate, so "undecided" is reported as a failure.
struct InputCheckOptions {
  std::size_t max_violations = 16;  ///< stop after this many violations
  /// (a) depth of the interval-arithmetic regularity certificate (hodograph
  /// bisection) before the exact decision (gcd + Sturm count) is used.
  int regularity_certificate_depth = 10;
  /// Depth limit for splitting a (proven regular) curve into guardable pieces
  /// (Def. 3.1). Terminates for regular curves by Prop. 3.2; reaching it is reported.
  int max_split_depth = 200;
  /// (c) a pair of pieces not sharing a permitted point is given up when both
  /// pieces' bounding boxes are smaller than 2^-generic_size_exponent times the
  /// instance's bounding-box size.
  int generic_size_exponent = 200;
  /// (c) a pair of pieces sharing a curve endpoint is given up after this many
  /// subdivision levels (a 1e-30 degree corner needs ~110).
  int shared_endpoint_depth = 2000;
  /// (c) at most this many piece-pair tests per pair of initial pieces (guards
  /// against overlapping curves, where the number of pairs grows geometrically).
  /// 2,000,000 certifies two curves 3e-10 apart in about 2 s.
  std::size_t max_pair_tests_per_pair = 2000000;
  /// Optional memo shared by repeated checks (InputCheckCache); nullptr: none.
  InputCheckCache* cache = nullptr;
  /// (c) only pairs with at least one curve among the first `pairs_with_first`
  /// of the set are tested (0: all pairs). (a) and (b) are checked for every
  /// curve, and every curve is split into guardable pieces as usual, so the
  /// answers for those pairs are the same as in a full check. For callers that
  /// only ask about a few curves among their neighbours (the clean-up's side
  /// points).
  std::size_t pairs_with_first = 0;
};

struct InputCheckStats {
  std::size_t pieces = 0;           ///< guardable pieces the curves were split into
  std::size_t pair_tests = 0;       ///< piece-pair tests, including those of subdivided pieces
  std::size_t filter_calls = 0;     ///< predicate evaluations attempted in interval arithmetic
  std::size_t exact_fallbacks = 0;  ///< of those, re-evaluated exactly (mpq_class)
  std::size_t candidate_pairs = 0;  ///< initial piece pairs whose boxes overlap (rtree query)
  std::size_t cached_pairs = 0;     ///< of those, skipped: their curve pair is in the cache as clean
};

struct InputCheckResult {
  std::vector<Violation> violations;
  InputCheckStats stats;
  bool ok() const { return violations.empty(); }
};

/// Checks assumptions (a), (b), (c) of BG Sec. 3.1 exactly.
/// Preconditions: every curve has >= 2 poles, weights empty or one positive
/// weight per pole, 0 <= t_start < t_end <= 1 (as curve_io guarantees).
/// Irregular curves are reported under (a) and excluded from (c). At a pair of
/// endpoints reported under (b) the tangents coincide, so separation near that
/// endpoint cannot be certified; (c) does not test those two curves there.
/// Cost: O(N log N) for N curves in general position (rtree over guardable
/// pieces); pairs of nearby pieces are refined by subdivision.
InputCheckResult check_input_assumptions(const CurveSet& set, const InputCheckOptions& opt = {});

/// Where check (a) fails on one curve: a parameter (of the curve restricted
/// to [t_start, t_end], reparametrised to [0, 1]) where c' = 0. `exact`: the
/// root is the rational lo == hi; otherwise lo < root < hi, the only root of
/// the square-free part of gcd(N_x, N_y) in [lo, hi] (N the derivative's
/// numerator, as in check (a)), hi - lo <= 2^-bits.
struct SingularParameter {
  Rational lo, hi;
  bool exact = false;
};

/// Every parameter where the restricted curve's derivative vanishes, in
/// increasing order (the exact decision of check (a): gcd, square-free part,
/// Sturm isolation). A constant curve (all poles equal) gives the single
/// interval [0, 1] with exact = false. Used by the clean-up (clean/) to cut
/// irregular curves at their irregular parameters.
std::vector<SingularParameter> singular_parameters(const InputCurve& c, int bits = 64);

}  // namespace bguard
