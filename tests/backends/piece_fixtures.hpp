// Hand-made pieces for construction tests.
#pragma once

#include <utility>

#include "backends/exact_backend.hpp"
#include "backends/piece.hpp"

namespace bguard::test {

/// The left-guarded piece (closed mode) of a polynomial curve, w_hat its width.
inline Piece<ExactBackend> left_piece(Poly<ExactBackend::FT> c) {
  Piece<ExactBackend> p;
  p.c = std::move(c);
  p.guard_right = false;
  p.w_hat = ExactBackend::norm(p.c.front() - p.c.back());
  return p;
}

inline Piece<ExactBackend> left_piece(const Poly<Rational>& c) { return left_piece(convert_poly<ExactBackend::FT>(c)); }

}  // namespace bguard::test
