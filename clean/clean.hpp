// bguard clean: a certified clean-up of messy curve input (BG Sec. 5.3,
// after TriWild's preprocessing), in five steps, one header each, after an
// optional step 0 (CleanOptions::rational, default keep: not run):
//   0. approximate_rational.hpp  rational curves replaced by cubic chains with a proven bound
//   1. degenerate_curves.hpp  point curves dropped; irregular curves straightened or cut at their singular parameters
//   2. duplicates.hpp         duplicates (also reversed) merged; overlapping straight pieces cut and kept once
//   3. intersections.hpp      split at crossings: exact where rational, else certified rounding
//   4. zero_angles.hpp        zero-angle corners opened by chords
//   5. fill_union.hpp         overlapping closed contours replaced by the boundary of their filled union
// then a final certification: the exact BG Sec. 3.1 check of the result;
// every curve it still finds at fault is rejected (dropped, logged with the
// check's message) until the check passes. Every change is logged with the
// input curve (index and id), the kind and the reason (clean_log_json()).
// A file that passes the check and has no degenerate curve comes back
// unchanged (with rational curves kept, the default).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "clean/work.hpp"

namespace bguard::clean {

struct CleanResult {
  CurveSet set;                 ///< the cleaned curves (passes check_input_assumptions)
  std::vector<Change> log;
  std::map<std::string, std::size_t> counts;  ///< changes by kind
  std::size_t input_curves = 0;
  std::size_t loops = 0;        ///< closed loops found in the input (union candidates)
  std::map<std::string, std::size_t> violations_before;  ///< the input's Sec. 3.1 check, by kind
  bool passes_after = false;    ///< the output's Sec. 3.1 check passed
};

/// Closed loops of curves consecutive in the file (each curve's end is the
/// next one's start, the last one's end the first one's start), of roles
/// boundary and interface, when the domain is closed or auto: the form of
/// `bguard import` and of hand-written closed domains. One shape.
std::vector<InputLoop> find_input_loops(const CurveSet& set);

/// Cleans `set`; `loops` / `rules` describe its filled shapes for step 5
/// (loops[i].shape indexes rules; empty loops: no union).
CleanResult clean_curves(const CurveSet& set, const std::vector<InputLoop>& loops, const std::vector<FillRule>& rules,
                         const CleanOptions& opt = {});

/// The clean-up log as JSON (docs/formats.md, "bguard-clean-log").
std::string clean_log_json(const CleanResult& r, const std::string& source, const std::string& output);

}  // namespace bguard::clean
