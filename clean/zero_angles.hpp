// Clean-up step 4 (bguard clean): zero-angle corners (BG Sec. 3.1 (b): two
// curves leaving a shared end point in the same direction cannot be
// separated by guarding triangles).
#pragma once

#include "clean/work.hpp"

namespace bguard::clean {

/// For every zero-angle corner the exact check reports: both curves' first
/// parameter interval [0, s] at that end (the same s for both, the longest
/// 2^-k, k >= 4, whose chords stay within the tolerance) is replaced by its
/// chord. The chords leave the corner in the directions of c(s) - c(0),
/// which differ at second order (curvature) where the tangents agree, so
/// the corner opens (`zero_angle_chord`, displacement logged); the next
/// round's exact check proves it. Corners that stay (curves that coincide
/// near the corner: overlapping pieces) are left to the final
/// certification, which rejects them with the check's reason.
void resolve_zero_angles(Work& w);

}  // namespace bguard::clean
