// Interval enclosures of exact numbers, for filters inside exact
// constructions (the predicates' filter of predicates.cpp, applied to the
// decisions a construction makes on the way: which vertex is lowest, which
// half-plane binds, the sign of an excess). A decision is taken from the
// intervals only when they prove it; otherwise the exact numbers decide, so
// every result is the exact one.
//
// CGAL::Interval_nt<false> needs the FPU rounding upward while it computes:
// every interval operation happens inside a `Protect` scope; the exact
// numbers are only read there (mpq_get_d is integer code).
#pragma once

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>

#include "backends/exact_backend.hpp"

namespace bguard::exact_iv {

using Iv = CGAL::Interval_nt<false>;
using Protect = CGAL::Protect_FPU_rounding<true>;

struct IvVec {
  Iv x, y;
};

inline Iv enclose(const ExactBackend::FT& q) { return Iv(ExactBackend::to_interval(q)); }
inline IvVec enclose(const Vec2<ExactBackend::FT>& p) { return {enclose(p.x), enclose(p.y)}; }

inline IvVec operator+(const IvVec& a, const IvVec& b) { return {a.x + b.x, a.y + b.y}; }
inline IvVec operator-(const IvVec& a, const IvVec& b) { return {a.x - b.x, a.y - b.y}; }
inline IvVec operator*(const Iv& s, const IvVec& a) { return {s * a.x, s * a.y}; }
inline Iv cross(const IvVec& a, const IvVec& b) { return a.x * b.y - a.y * b.x; }
inline Iv dot(const IvVec& a, const IvVec& b) { return a.x * b.x + a.y * b.y; }

/// Both bounds finite (a division by an interval containing 0, or an
/// overflow, gives infinite or NaN bounds: nothing is then decided).
inline bool finite(const Iv& v) { return std::isfinite(v.inf()) && std::isfinite(v.sup()); }

/// The sign if the interval proves it, else 2.
inline int certain_sign(const Iv& v) {
  if (!finite(v)) return 2;
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  return 2;
}

/// -1 / +1 if the intervals prove a < b / a > b, else 0 (undecided).
inline int certain_order(const Iv& a, const Iv& b) {
  if (!finite(a) || !finite(b)) return 0;
  if (a.sup() < b.inf()) return -1;
  if (a.inf() > b.sup()) return 1;
  return 0;
}

/// An enclosure of max(a, b) for enclosures a, b (NaN stays NaN: not finite).
inline Iv max(const Iv& a, const Iv& b) {
  if (!finite(a) || !finite(b)) return Iv::largest();
  return Iv(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}

}  // namespace bguard::exact_iv
