// A portable pseudo-random generator for the dataset generators.
//
// Byte-identical datasets on every machine need a generator whose output is
// fixed by this code alone: std::uniform_*_distribution differ between
// standard libraries, so bguard uses its own xoshiro256** (Blackman & Vigna
// 2018), seeded through splitmix64, and derives every value from its 64-bit
// integer outputs by exact operations (integer rejection sampling; a double in
// [0,1) from 53 bits, which is exact).
#pragma once

#include <cstdint>
#include <string_view>

namespace bguard::gen {

/// splitmix64 step: advances `state` and returns the next output.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// FNV-1a of a name: mixes the dataset name into instance seeds.
inline std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& v : s_) v = splitmix64(x);
  }
  /// xoshiro256**.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform integer in [0, n), n >= 1, unbiased (rejection of the top remainder).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t(0) - (~std::uint64_t(0) % n);
    std::uint64_t v;
    do v = next();
    while (v >= limit);
    return v % n;
  }
  /// Uniform integer in [lo, hi].
  std::int64_t range(std::int64_t lo, std::int64_t hi) { return lo + std::int64_t(below(std::uint64_t(hi - lo) + 1)); }
  /// Uniform double in [0, 1): 53 random bits, exact.
  double unit() { return double(next() >> 11) * 0x1p-53; }
  /// Uniform double in [a, b) (one rounded multiply-add; deterministic, no contraction).
  double uniform(double a, double b) { return a + (b - a) * unit(); }
  bool chance(double p) { return unit() < p; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace bguard::gen
