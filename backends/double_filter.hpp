// The semi-static filter of the double predicates (FloatBackend's inline
// fast paths, backends/float_backend.hpp, and predicates.cpp's exact
// backends): one definition of the bound.
#pragma once

#include <cmath>

namespace bguard::double_filter {

// Below this magnitude a product may have lost bits to gradual underflow,
// which the relative error bound does not cover: decide exactly instead.
constexpr double kUnderflowGuard = 1e-290;

// Error bounds for expressions of exact double inputs evaluated in double
// (Shewchuk 1997, "Adaptive precision floating-point arithmetic"): for
// a*b - c*d the computed value errs by at most (3u + 16u^2)(|ab| + |cd|) with
// u = 2^-53; orient2d on differences of inputs has the same bound ccwerrboundA.
constexpr double kU = 1.1102230246251565e-16;  // 2^-53
constexpr double kTwoProductBound = (3.0 + 16.0 * kU) * kU;

/// The semi-static filter on l - r, with l and r the two rounded products of
/// a 2x2 determinant or dot product: its sign when certain, else 2.
inline int filtered_sign(double l, double r) {
  const double det = l - r;
  const double bound = kTwoProductBound * (std::fabs(l) + std::fabs(r));
  if (bound > kUnderflowGuard && std::isfinite(bound)) {
    if (det > bound) return 1;
    if (-det > bound) return -1;
  }
  return 2;
}

}  // namespace bguard::double_filter
