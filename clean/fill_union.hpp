// Clean-up step 5 (bguard clean): the union of overlapping closed contours
// under the fill rule, so that glyphs and clip art whose contours overlap on
// purpose mesh as the filled region they draw (BG Sec. 3.4, Remark "closed
// domain": the domain is bounded by the boundary curves, interface curves lie
// inside it).
//
// After step 3 every crossing is a shared vertex, so each shape's winding
// number is constant on either side of a piece near its midpoint m. Each
// piece of a loop that steps 2-4 changed is classified by the windings of
// two points q+- = m +- delta n (n normal to the tangent at m), certified to
// lie on the two sides of the piece and nowhere else: the exact Sec. 3.1
// check of the piece's halves, the segments m q+ and m q- and every curve
// near them finds no violation involving the halves or the segments (so
// each segment meets the curves only at m). The windings of q+- around each
// shape's loops (closed chains of the current pieces) are exact
// (core/loop_area winding_number()); a side is filled by a shape when the
// shape's fill rule fills its winding there. A piece whose two sides are
// filled by the same set of shapes (both inside, or both outside) is dropped
// (`union_dropped`); one with exactly one side filled is a `boundary`, one
// with both sides filled by different sets of shapes an `interface`
// (`union_role`, logged when the role changes). Loops no step changed keep
// their roles (the importer's roles are exact for loops that do not cross).
#pragma once

#include "clean/work.hpp"

namespace bguard::clean {

void union_filled_loops(Work& w);

}  // namespace bguard::clean
