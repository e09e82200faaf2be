#include "backends/exact_combination.hpp"

#include <algorithm>

namespace bguard {

namespace {
constexpr unsigned long kOddPrimes[] = {3, 5, 7, 11, 13, 17, 19, 23, 29, 31};
constexpr unsigned long kOddPrimeProduct = 3UL * 5 * 7 * 11 * 13 * 17 * 19 * 23 * 29 * 31;  // < 2^37
static_assert(RationalCombination::kMaxCoefficient == 31, "kOddPrimes lists the odd primes up to kMaxCoefficient");
/// x without its prime factors <= RationalCombination::kMaxCoefficient (x > 0).
void large_part(const mpz_class& x, mpz_class& out) {
  out = x;
  if (out == 1) return;
  mpz_tdiv_q_2exp(out.get_mpz_t(), out.get_mpz_t(), mpz_scan1(out.get_mpz_t(), 0));
  const unsigned long r = mpz_fdiv_ui(out.get_mpz_t(), kOddPrimeProduct);
  for (unsigned long p : kOddPrimes) {
    if (r % p != 0) continue;
    mpz_class pp = p;
    mpz_remove(out.get_mpz_t(), out.get_mpz_t(), pp.get_mpz_t());
  }
}
}  // namespace

RationalCombination::RationalCombination(const Rational* x0, const Rational* x1, const Rational* x2)
    : x_{x0, x1, x2} {}

const mpz_class& RationalCombination::pair_gcd(unsigned i, unsigned j) const {
  std::optional<mpz_class>& g = pair_gcds_[i + j - 1];  // (0,1) -> 0, (0,2) -> 1, (1,2) -> 2
  if (!g) {
    g.emplace();
    mpz_gcd(g->get_mpz_t(), x_[i]->get_den_mpz_t(), x_[j]->get_den_mpz_t());
  }
  return *g;
}

const RationalCombination::Subset& RationalCombination::subset(unsigned mask) const {
  Subset& s = subsets_[mask];
  if (s.ready) return s;
  unsigned t[3], count = 0;
  for (unsigned i = 0; i < 3; ++i)
    if (mask >> i & 1u) t[count++] = i;
  auto den = [&](unsigned i) -> const mpz_class& { return x_[t[i]]->get_den(); };
  // L (header comment) and cof[i] = L / d_i from the pairs' gcds (no long
  // division); G: the lcm of the large parts (primes > kMaxCoefficient) of
  // the gcds met on the way, a divisor of L holding every prime that can
  // divide N with its full power in L.
  mpz_class q, big;
  std::array<mpz_class, 3> cof;
  s.lcm = den(0);
  cof[0] = 1;
  s.g_big = 1;
  if (count >= 2) {
    const mpz_class& g = pair_gcd(t[0], t[1]);
    mpz_divexact(cof[0].get_mpz_t(), den(1).get_mpz_t(), g.get_mpz_t());  // d_1 / g
    mpz_divexact(cof[1].get_mpz_t(), den(0).get_mpz_t(), g.get_mpz_t());  // d_0 / g
    s.lcm *= cof[0];
    large_part(g, s.g_big);
  }
  if (count == 3) {
    // gcd(lcm(d_0, d_1), d_2) = lcm(gcd(d_0, d_2), gcd(d_1, d_2)) from the pairs' gcds.
    const mpz_class& g02 = pair_gcd(t[0], t[2]);
    const mpz_class& g12 = pair_gcd(t[1], t[2]);
    mpz_class h;
    mpz_lcm(h.get_mpz_t(), g02.get_mpz_t(), g12.get_mpz_t());
    mpz_divexact(q.get_mpz_t(), den(2).get_mpz_t(), h.get_mpz_t());  // d_2 / h
    mpz_divexact(cof[2].get_mpz_t(), s.lcm.get_mpz_t(), h.get_mpz_t());  // lcm(d_0, d_1) / h
    cof[0] *= q;
    cof[1] *= q;
    s.lcm *= q;
    large_part(h, big);
    mpz_lcm(s.g_big.get_mpz_t(), s.g_big.get_mpz_t(), big.get_mpz_t());
  }
  // The primes <= kMaxCoefficient with their full power in L: 2 from the
  // lowest set bit, the odd ones from one remainder.
  s.g_twos = mpz_scan1(s.lcm.get_mpz_t(), 0);
  s.g_small = 1;
  const unsigned long r = mpz_fdiv_ui(s.lcm.get_mpz_t(), kOddPrimeProduct);
  for (unsigned long p : kOddPrimes) {
    if (r % p != 0) continue;
    mpz_class rest, pp = p, f;
    const unsigned long e = mpz_remove(rest.get_mpz_t(), s.lcm.get_mpz_t(), pp.get_mpz_t());
    mpz_pow_ui(f.get_mpz_t(), pp.get_mpz_t(), e);
    s.g_small *= f;
  }
  for (unsigned i = 0; i < count; ++i) s.scaled[t[i]] = x_[t[i]]->get_num() * cof[i];
  s.ready = true;
  return s;
}

namespace {
/// Divides num and den (of a rational being built) by g.
void divide_both(mpz_ptr num, mpz_ptr den, const mpz_class& g) {
  mpz_divexact(num, num, g.get_mpz_t());
  mpz_divexact(den, den, g.get_mpz_t());
}
}  // namespace

Rational RationalCombination::operator()(std::array<unsigned long, 3> c, unsigned long k) const {
  Rational r;
  many(&c, 1, k, &r);
  return r;
}

void RationalCombination::many(const std::array<unsigned long, 3>* c, std::size_t count, unsigned long k,
                               Rational* out) const {
  // Per value: its subset, N and k L (num and den of out[v]), the powers of 2
  // and the small odd primes removed at once; the values of one subset then
  // share one gcd with the subset's large part (header comment).
  std::array<std::size_t, 8> pending_count{};
  std::array<std::array<std::size_t, 16>, 8> pending{};
  for (std::size_t v = 0; v < count; ++v) {
    unsigned mask = 0;
    bool small = k <= kMaxCoefficient;
    for (unsigned i = 0; i < 3; ++i)
      if (c[v][i] != 0) {
        mask |= 1u << i;
        small = small && c[v][i] <= kMaxCoefficient;
      }
    Rational& r = out[v];
    if (mask == 0) {
      r = 0;
      continue;
    }
    if (!small) {  // outside the proof's premise: plain rational arithmetic
      r = 0;
      for (unsigned i = 0; i < 3; ++i)
        if (c[v][i] != 0) r += Rational(mpz_class(c[v][i])) * *x_[i];
      r /= Rational(mpz_class(k));
      continue;
    }
    const Subset& s = subset(mask);
    mpz_ptr num = mpq_numref(r.get_mpq_t());
    mpz_ptr den = mpq_denref(r.get_mpq_t());
    mpz_set_ui(num, 0);
    for (unsigned i = 0; i < 3; ++i)
      if (c[v][i] != 0) mpz_addmul_ui(num, s.scaled[i].get_mpz_t(), c[v][i]);
    if (mpz_sgn(num) == 0) {
      mpz_set_ui(den, 1);
      continue;
    }
    mpz_mul_ui(den, s.lcm.get_mpz_t(), k);
    // gcd(N, k g) = gcd(N, 2^a) gcd(N, k' g_small) gcd(N, g_big) over coprime parts
    // (k' the odd part of k, g_small the primes <= kMaxCoefficient of g's odd part).
    const unsigned long kt = static_cast<unsigned long>(__builtin_ctzl(k)), ko = k >> kt;
    const unsigned long twos = std::min<unsigned long>(mpz_scan1(num, 0), s.g_twos + kt);
    if (twos > 0) {
      mpz_tdiv_q_2exp(num, num, twos);
      mpz_tdiv_q_2exp(den, den, twos);
    }
    if (mpz_fits_ulong_p(s.g_small.get_mpz_t()) && mpz_get_ui(s.g_small.get_mpz_t()) <= ~0UL / ko) {
      const unsigned long gs = mpz_get_ui(s.g_small.get_mpz_t()) * ko;
      if (gs != 1) {
        const unsigned long gg = mpz_gcd_ui(nullptr, num, gs);
        if (gg != 1) {
          mpz_divexact_ui(num, num, gg);
          mpz_divexact_ui(den, den, gg);
        }
      }
    } else {
      mpz_class kg, gg;
      mpz_mul_ui(kg.get_mpz_t(), s.g_small.get_mpz_t(), ko);
      mpz_gcd(gg.get_mpz_t(), num, kg.get_mpz_t());
      if (gg != 1) divide_both(num, den, gg);
    }
    if (s.g_big != 1) {
      if (pending_count[mask] == pending[mask].size()) {  // full: settle alone
        mpz_class gg;
        mpz_gcd(gg.get_mpz_t(), num, s.g_big.get_mpz_t());
        if (gg != 1) divide_both(num, den, gg);
      } else {
        pending[mask][pending_count[mask]++] = v;
      }
    }
  }
  // gcd(N_v, g_big) for the values of a subset at once: no prime of g_big
  // divides any N_v iff gcd(prod_v N_v mod g_big, g_big) = 1; else one by one.
  for (unsigned mask = 1; mask < 8; ++mask) {
    const std::size_t np = pending_count[mask];
    if (np == 0) continue;
    const mpz_class& gb = subsets_[mask].g_big;
    bool each = np == 1;
    if (!each) {
      mpz_class prod, r;
      mpz_mod(prod.get_mpz_t(), mpq_numref(out[pending[mask][0]].get_mpq_t()), gb.get_mpz_t());
      for (std::size_t t = 1; t < np; ++t) {
        mpz_mod(r.get_mpz_t(), mpq_numref(out[pending[mask][t]].get_mpq_t()), gb.get_mpz_t());
        prod *= r;
        mpz_mod(prod.get_mpz_t(), prod.get_mpz_t(), gb.get_mpz_t());
      }
      mpz_gcd(r.get_mpz_t(), prod.get_mpz_t(), gb.get_mpz_t());
      each = r != 1;
    }
    if (!each) continue;
    for (std::size_t t = 0; t < np; ++t) {
      Rational& r = out[pending[mask][t]];
      mpz_class gg;
      mpz_gcd(gg.get_mpz_t(), mpq_numref(r.get_mpq_t()), gb.get_mpz_t());
      if (gg != 1) divide_both(mpq_numref(r.get_mpq_t()), mpq_denref(r.get_mpq_t()), gg);
    }
  }
}

void PointCombination::many(const std::array<unsigned long, 3>* c, std::size_t count, unsigned long k,
                            Vec2<Rational>* out) const {
  std::vector<Rational> xs(count), ys(count);
  x_.many(c, count, k, xs.data());
  y_.many(c, count, k, ys.data());
  for (std::size_t v = 0; v < count; ++v) out[v] = Vec2<Rational>(std::move(xs[v]), std::move(ys[v]));
}

}  // namespace bguard
