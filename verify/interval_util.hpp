// Rigorous interval enclosure of exact rationals for the floating-point filters.
#pragma once

#include <CGAL/Interval_nt.h>
#include <gmpxx.h>

#include <cmath>
#include <limits>

namespace bguard::verify {

/// Smallest-effort enclosure of q: the exact double when q is one (integers and
/// dyadic rationals with <= 53 significant bits), otherwise [d, next double away
/// from zero] around d = mpq_get_d(q), which truncates toward zero. Works under
/// any rounding mode (mpq_get_d truncates by definition).
inline CGAL::Interval_nt<false> enclose(const mpq_class& q) {
  using I = CGAL::Interval_nt<false>;
  const int s = sgn(q);
  if (s == 0) return I(0);
  const double d = q.get_d();
  if (!std::isfinite(d)) return I::largest();
  const mpz_srcptr num = q.get_num_mpz_t(), den = q.get_den_mpz_t();
  const std::size_t nbits = mpz_sizeinbase(num, 2);
  const bool den_pow2 = mpz_popcount(den) == 1;
  if (den_pow2 && nbits - mpz_scan1(num, 0) <= 53 && d != 0 && std::fabs(d) >= std::numeric_limits<double>::min())
    return I(d);
  const double away = std::nextafter(d, s > 0 ? std::numeric_limits<double>::infinity()
                                               : -std::numeric_limits<double>::infinity());
  return s > 0 ? I(d, away) : I(away, d);
}

}  // namespace bguard::verify
