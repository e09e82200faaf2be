// Every backend test runs on every backend (GoogleTest typed tests).
#pragma once

#include <gtest/gtest.h>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "core/bezier.hpp"

namespace bguard::test {

using AllBackends = ::testing::Types<ExactBackend, FloatBackend>;

struct BackendName {
  template <class B>
  static std::string GetName(int) { return B::name; }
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
