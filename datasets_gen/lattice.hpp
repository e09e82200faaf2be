// Internal: integer-lattice curves and double helpers shared by the generators.
//
// Random instances are built in "lattice units": every control point is an
// integer point (int64), and the file coordinate is that integer times
// size / 2^22 (exact rationals; dyadic, i.e. exact doubles, for integer sizes).
// Constructions are done in doubles (IEEE basic operations only) and rounded
// to the lattice with std::llround (round half away from zero; independent of
// the rounding mode).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "datasets_gen/detmath.hpp"
#include "datasets_gen/prng.hpp"

namespace bguard::gen {

inline constexpr std::int64_t kLattice = std::int64_t(1) << 22;  ///< lattice units per domain size

struct IPt {
  std::int64_t x = 0, y = 0;
  friend bool operator==(const IPt& a, const IPt& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const IPt& a, const IPt& b) { return !(a == b); }
};
struct DPt {
  double x = 0, y = 0;
};
inline DPt operator+(DPt a, DPt b) { return {a.x + b.x, a.y + b.y}; }
inline DPt operator-(DPt a, DPt b) { return {a.x - b.x, a.y - b.y}; }
inline DPt operator*(double s, DPt a) { return {s * a.x, s * a.y}; }
inline double dcross(DPt a, DPt b) { return a.x * b.y - a.y * b.x; }
inline double ddot(DPt a, DPt b) { return a.x * b.x + a.y * b.y; }
inline double dnorm(DPt a) { return std::sqrt(a.x * a.x + a.y * a.y); }
inline DPt dperp(DPt a) { return {-a.y, a.x}; }
inline DPt to_d(IPt p) { return {double(p.x), double(p.y)}; }
inline IPt snap(DPt p) { return {std::llround(p.x), std::llround(p.y)}; }
inline DPt unit_dir(double angle) {
  double s, c;
  det_sincos(angle, &s, &c);
  return {c, s};
}
/// Exact cross product of integer vectors (|coordinates| < 2^62).
inline __int128 icross(IPt a, IPt b) { return __int128(a.x) * b.y - __int128(a.y) * b.x; }
inline IPt isub(IPt a, IPt b) { return {a.x - b.x, a.y - b.y}; }
inline IPt iadd(IPt a, IPt b) { return {a.x + b.x, a.y + b.y}; }

/// A curve under construction: lattice poles, optional weights.
struct LCurve {
  std::vector<IPt> poles;
  std::vector<Rational> weights;  ///< empty: polynomial
  std::string id;
  CurveRole role = CurveRole::boundary;
};

/// File curves: coordinate = lattice integer * unit.
CurveSet to_curve_set(const std::vector<LCurve>& cs, const Rational& unit, DomainMode mode);

/// A random weight in (0.1, 10) (RBG Sec. 5): k / 2^16, with probability 1/2
/// uniform in (0.1, 1), else uniform in (1, 10), so that both sides of 1 are
/// equally likely (a log-symmetric spread).
Rational random_weight(Rng& rng);

/// Positive double weight rounded to a dyadic with 32 fractional bits (> 0).
Rational snap_weight(double w);

}  // namespace bguard::gen
