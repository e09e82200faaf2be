// Clean-up step 1 (bguard clean): degenerate and irregular curves.
//
// BG Sec. 3.1 (a) asks for c'(t) != 0 on [0, 1]; BG Sec. 5.3 notes that the
// clip-art clean-up of TriWild does not treat irregular curves (first or
// last two control points coincide), which fonts and clip art have often.
#pragma once

#include "clean/work.hpp"

namespace bguard::clean {

/// Drops every curve whose control points all coincide (a point: zero
/// length, derivative identically zero). Logged as point_curve_dropped.
void drop_degenerate_curves(Work& w);

/// Repairs curves whose derivative vanishes somewhere (the parameters of
/// check (a), core/input_checks singular_parameters()):
///  * collinear, monotone control points (e.g. a TrueType quadratic whose
///    off-curve point repeats an end): the trace is exactly the segment
///    between the ends, written as a line (`irregular_straightened`, exact
///    trace, new parametrisation);
///  * otherwise a short parameter interval around each singular parameter
///    (an end repetition at t = 0 or 1, or an interior cusp, rational or
///    isolated in an interval of width 2^-64) is replaced by its chord, the
///    curve split there (`irregular_chord`): the rest has no singular
///    parameter, so it is regular; the interval is the longest 2^-k (k >= 4)
///    for which the chord is within the tolerance of the sub-curve (the
///    logged displacement bound, squared_chord_deviation());
///  * rejected (`irregular_rejected`, dropped) when no such interval exists.
void repair_irregular_curves(Work& w);

}  // namespace bguard::clean
