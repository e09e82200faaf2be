// Clean-up step 6 (CleanOptions::coordinates, default nearest_double): the
// output's control points written as the nearest doubles.
//
// Why: splitting at algebraic crossings (step 3) and the approximation of
// step 0 create control points that are exact rationals with long
// denominators (a cubic cut at t = k/2^46 has control points over 2^138).
// They are exact, but the float backend rounds its input to doubles, and the
// rounded set can violate BG Sec. 3.1 where the exact one does not (BG Table
// 2 meshes double input), and the exact backend pays for every bit of them
// in every later construction. Input coordinates need the same treatment:
// SVG's decimals are read exactly (227.772 = 56943/250), and a piece the
// clean-up cut next to such a point can be shorter than an ulp, which only
// the rounding reveals. So every control point is rounded, coordinate by
// coordinate (a shared end point is rounded the same way in every piece:
// rounding is a function of the exact point), but the set is rounded only
// if the exact Sec. 3.1 check still passes on the rounded set; the pieces a
// violation names are written more finely (first on a dyadic grid 2^-64 of
// the input's size, short numbers still; then exact), their end points too in
// every piece that shares them, and the check runs again. So the output
// always passes the check, and a file whose coordinates are doubles is left
// as it is. Weights stay exact: moving only the control points of a rational
// curve moves each curve point by a convex combination of the control-point
// moves, so the logged bound max |P' - P| holds for rational pieces too.
#pragma once

#include "clean/work.hpp"

namespace bguard::clean {

void round_coordinates_to_doubles(Work& w);

}  // namespace bguard::clean
