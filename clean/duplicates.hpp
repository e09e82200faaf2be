// Clean-up step 2 (bguard clean): duplicates and overlapping straight pieces,
// after TriWild's preprocessing (BG Sec. 5.3: clip art has duplicates and
// overlaps). All exact.
#pragma once

#include "clean/work.hpp"

namespace bguard::clean {

/// Merges curves that are the same parametrised curve, forwards or
/// backwards (after restriction to their crops and degree elevation to a
/// common degree; rational curves with proportional weights): the later one
/// is replaced by the earlier (`duplicate_merged`, `reversed_duplicate_merged`).
/// Both stay in their loops, so the union (step 5) still counts both.
void merge_duplicates(Work& w);

/// Straight pieces (lines, and curves whose control points are collinear
/// and monotone) on one line whose extents overlap in more than a point are
/// cut at every end point of the group and each elementary segment is kept
/// once (`collinear_overlap_merged`): the pieces then share end points
/// exactly and no two overlap (BG Sec. 3.1 (c)). A straight curve of higher
/// degree becomes lines there (same trace).
void merge_collinear_overlaps(Work& w);

}  // namespace bguard::clean
