// Internal: the random generators (BG Sec. 5.2, RBG Sec. 5). Each returns a
// proven instance (core/input_checks.hpp) and counts failed candidate proofs.
#pragma once

#include "datasets_gen/datasets.hpp"
#include "datasets_gen/lattice.hpp"

namespace bguard::gen {

/// Parameters common to the random generators (validated by the caller).
struct RandomParams {
  int degree = 3;            ///< >= 1 (B: >= 2)
  std::size_t curves = 50;   ///< target curve count
  bool rational = false;
  Rational unit;             ///< file units per lattice unit (size / 2^22)
};

/// A: `curves` curves forming a closed C0 loop with corners (star-shaped around
/// the domain centre; every curve's control points lie in its own angular
/// sector, so non-adjacent curves are disjoint by the convex-hull property
/// and corners cannot have angle zero; the proof confirms it).
Instance generate_A(Rng& rng, const RandomParams& p);
/// B: the same kind of loop, C1 (equal end derivatives; for rational curves
/// the weights next to a joint are equal as well), hence without corners.
/// Degree 2 is a closed quadratic B-spline (G1 only when rational).
Instance generate_B(Rng& rng, const RandomParams& p);
/// C: `curves` isolated curves spread uniformly over a rectangle of aspect 4:3
/// whose area grows with the curve count (width sqrt(curves/100) * size).
Instance generate_C(Rng& rng, const RandomParams& p);
/// D: random curves intersected and split at their crossings into about
/// `curves` pieces (+-10%); the four pieces at a crossing share one exact
/// lattice point (a valence-4 branch point).
Instance generate_D(Rng& rng, const RandomParams& p);

}  // namespace bguard::gen
