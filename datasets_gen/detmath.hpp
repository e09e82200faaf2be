// Deterministic elementary functions for coordinate construction.
//
// libm's sin/cos are not correctly rounded and differ between platforms, so a
// coordinate computed with them could differ by an ulp from one machine to the
// next and change a lattice rounding. These versions use only IEEE-754
// +, -, *, / (correctly rounded everywhere; datasets_gen is compiled with
// -ffp-contract=off so no fused multiply-add changes a result) in a fixed
// order. std::sqrt is correctly rounded by IEEE-754 and is used as is.
// Accuracy (~1e-15) is irrelevant: every coordinate is then rounded to the
// integer lattice and the result is *proven* by the exact input checks.
#pragma once

#include <cmath>
#include <cstdint>

namespace bguard::gen {

inline constexpr double kPi = 3.141592653589793116;  // nearest double to pi

/// sin and cos of x, |x| <= 1e6, deterministic (Cody-Waite reduction by pi/2,
/// Taylor polynomials on [-pi/4, pi/4]).
inline void det_sincos(double x, double* s, double* c) {
  // pi/2 split in a 33-bit head (exact products with small k) and a tail.
  constexpr double kHalfPiHi = 1.5707963267341256;     // 6746518852 * 2^-32
  constexpr double kHalfPiLo = 6.077100506506192e-11;  // pi/2 - kHalfPiHi
  const double kf = std::nearbyint(x * (2.0 / kPi));
  const double r = (x - kf * kHalfPiHi) - kf * kHalfPiLo;
  const double r2 = r * r;
  // Horner with fixed coefficients 1/k!.
  double ps = 1.0 / 355687428096000.0;  // 1/17!
  ps = 1.0 / 1307674368000.0 - r2 * ps;  // 1/15!
  ps = 1.0 / 6227020800.0 - r2 * ps;     // 1/13!
  ps = 1.0 / 39916800.0 - r2 * ps;
  ps = 1.0 / 362880.0 - r2 * ps;
  ps = 1.0 / 5040.0 - r2 * ps;
  ps = 1.0 / 120.0 - r2 * ps;
  ps = 1.0 / 6.0 - r2 * ps;
  const double sr = r - r * r2 * ps;
  double pc = 1.0 / 6402373705728000.0;  // 1/18!
  pc = 1.0 / 20922789888000.0 - r2 * pc;  // 1/16!
  pc = 1.0 / 87178291200.0 - r2 * pc;     // 1/14!
  pc = 1.0 / 479001600.0 - r2 * pc;
  pc = 1.0 / 3628800.0 - r2 * pc;
  pc = 1.0 / 40320.0 - r2 * pc;
  pc = 1.0 / 720.0 - r2 * pc;
  pc = 1.0 / 24.0 - r2 * pc;
  pc = 0.5 - r2 * pc;
  const double cr = 1.0 - r2 * pc;
  const long q = long(kf) & 3;
  switch (q) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
  }
}
inline double det_sin(double x) { double s, c; det_sincos(x, &s, &c); return s; }
inline double det_cos(double x) { double s, c; det_sincos(x, &s, &c); return c; }

}  // namespace bguard::gen
