#include "datasets_gen/lattice.hpp"

namespace bguard::gen {

CurveSet to_curve_set(const std::vector<LCurve>& cs, const Rational& unit, DomainMode mode) {
  CurveSet set;
  set.format = "bguard-curves";
  set.domain = mode;
  set.curves.reserve(cs.size());
  for (const auto& c : cs) {
    InputCurve in;
    in.id = c.id;
    in.role = c.role;
    for (const auto& p : c.poles) in.poles.push_back({Rational(mpz_class(long(p.x))) * unit, Rational(mpz_class(long(p.y))) * unit});
    in.weights = c.weights;
    set.curves.push_back(std::move(in));
  }
  return set;
}

Rational random_weight(Rng& rng) {
  // (0.1, 1): k in [6554, 65535]; (1, 10): k in [65537, 655359]; weight k / 2^16.
  const std::int64_t k = rng.chance(0.5) ? rng.range(6554, 65535) : rng.range(65537, 655359);
  Rational q{mpz_class(long(k)), mpz_class(65536)};
  q.canonicalize();
  return q;
}

Rational snap_weight(double w) {
  long k = std::lround(w * 4294967296.0);
  if (k < 1) k = 1;
  Rational q{mpz_class(k), mpz_class(1) << 32};
  q.canonicalize();
  return q;
}

}  // namespace bguard::gen
