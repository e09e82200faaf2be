// Every backend test runs on every backend, and every construction test on
// every construction x backend (GoogleTest typed tests).
#pragma once

#include <gtest/gtest.h>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/variant.hpp"
#include "core/bezier.hpp"

namespace bguard::test {

using AllBackends = ::testing::Types<ExactBackend, FloatBackend>;

struct BackendName {
  template <class B>
  static std::string GetName(int) { return B::name; }
};

/// One construction on one backend, as a typed-test parameter.
template <class B, ConstructionId C>
struct Variant_ {
  using Backend = B;
  static constexpr ConstructionId construction = C;
};

/// Every construction on every backend.
using AllVariants = ::testing::Types<Variant_<ExactBackend, ConstructionId::bg>, Variant_<FloatBackend, ConstructionId::bg>,
                                     Variant_<ExactBackend, ConstructionId::rbg>, Variant_<FloatBackend, ConstructionId::rbg>,
                                     Variant_<ExactBackend, ConstructionId::rbg_conepair>,
                                     Variant_<FloatBackend, ConstructionId::rbg_conepair>,
                                     Variant_<ExactBackend, ConstructionId::rbg_visibility>,
                                     Variant_<FloatBackend, ConstructionId::rbg_visibility>>;
struct VariantName {
  template <class T>
  static std::string GetName(int) {
    std::string s = std::string(to_string(T::construction)) + "_" + T::Backend::name;
    for (char& ch : s)
      if (ch == '-') ch = '_';
    return s;
  }
};

/// Points from exact rationals (nearest double for the float backend).
template <class B>
Vec2<typename B::FT> P(const Rational& x, const Rational& y) {
  return {B::from_rational(x), B::from_rational(y)};
}

template <class B>
Poly<typename B::FT> poly(std::initializer_list<std::pair<Rational, Rational>> pts) {
  Poly<typename B::FT> c;
  for (const auto& [x, y] : pts) c.push_back(P<B>(x, y));
  return c;
}

}  // namespace bguard::test
