// Clean-up step 3 (bguard clean): split at intersections so that pieces
// share end points exactly (BG Sec. 3.1 (c): curves may meet only at shared
// end points; TriWild's preprocessing splits clip art at its crossings).
//
// Crossing parameters of polynomial and rational curves are algebraic in
// general. Each round runs the exact Sec. 3.1 check; for every pair it
// reports as intersecting, the crossings are located by subdivision and
// Newton's method in doubles (a search only: nothing found this way is
// trusted), then made exact:
//  * exact where the crossing is rational: both curves are evaluated
//    exactly at the simplest rationals near the located parameters (and a
//    line is solved exactly for the point of the other curve); if the two
//    points are equal, both curves are split there (`split_exact`,
//    displacement 0) - segment-segment crossings always are;
//  * an end point of one curve on the other (T-junction): the other is split
//    at its exact parameter when the search finds it, else at a nearby
//    rational parameter with the split end moved onto the end point;
//  * otherwise certified rounding (`split_rounded`): both curves are split
//    at short rationals within 2^-46 of the located parameters and the moved
//    curve's two new end points (a line's, when one of them is a line) are
//    set to the other's exact split point X. Moving one end control point by
//    d moves every point of a piece by at most d (its Bernstein weight is at
//    most 1), so the logged displacement is |X - old| (exact, rounded up);
//    it must be within the tolerance.
// The next round's exact check proves the result (or finds what is left);
// what still intersects after the last round is left to the final
// certification, which rejects it with the check's reason.
// A curve reported as intersecting itself is bisected exactly at t = 1/2
// (`self_intersection_split`), its halves are then a pair.
#pragma once

#include <vector>

#include "clean/work.hpp"
#include "clean/curve_ops.hpp"

namespace bguard::clean {

/// A located crossing of two curves (double parameters on their restricted
/// forms), from find_crossings().
struct Crossing {
  double ta = 0, tb = 0;
};

/// Subdivision (to flat pieces, chords intersected) and Newton refinement in
/// doubles; at most `max_pair_tests` piece pairs. A search, not a proof.
std::vector<Crossing> find_crossings(const HomogeneousCurve& a, const HomogeneousCurve& b, double flat_tol,
                                     std::size_t max_pair_tests);

void split_at_intersections(Work& w);

}  // namespace bguard::clean
