// Certified constructions of the float backend (issue 11; BG Sec. 3.7, the
// paper's "Float" version, and its Table 2 failures).
//
// A double construction that divides by, or otherwise depends on, a rounded
// quantity can be arbitrarily wrong although every decision before it was
// exact (the sign of a cross product of 2^-42 decides "not parallel", its
// rounded value 0.0 is then the divisor). Where a filter cannot vouch for
// the double result, the float backend constructs that point, guard or net
// exactly from its own doubles (the exact backend's numbers), rounds it to
// nearest and checks the rounded result with the exact predicates before it
// is used; what remains a failure is a measured one (which construction,
// which check, where). Every fallback is counted (per stage, like the
// predicates' exact fallbacks; pipeline.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "core/inline_rational.hpp"
#include "core/rational.hpp"
#include "core/vec2.hpp"

namespace bguard {

/// Per-thread counters of the float backend's exact constructions; the
/// pipeline reports each stage's share as stage counters.
struct FallbackStats {
  std::uint64_t intersections = 0;  ///< line intersections constructed exactly (ill-conditioned in doubles)
  std::uint64_t guards = 0;         ///< guards / envelopes constructed exactly (the double one failed its check)
  std::uint64_t nets = 0;           ///< element nets constructed exactly (the double one failed the premise)
  std::uint64_t det_certified = 0;  ///< rounded exact nets that failed the premise but whose det J was certified > 0
};
inline FallbackStats& fallback_stats() {
  thread_local FallbackStats s;
  return s;
}

namespace float_fallback {

/// Whether the double intersection of the lines p + s u and q + t v is
/// vouched for. Its divisor is cross(u, v) = a - b with a = u.x v.y,
/// b = u.y v.x; when u and v themselves carry relative errors up to 2^-53
/// per coordinate (differences of doubles), the computed divisor is within
/// 5 2^-53 (|a| + |b|) of the exact one, and the numerator cross(q - p, v)
/// within 5 2^-53 |q - p| |v| (1-norms). With |a - b| > 2^-16 (|a| + |b|)
/// (the lines meet at an angle whose sine is above about 2^-16) the parameter
/// s has a relative error below 2^-34 and an absolute one below 2^-33 |q - p| / |u|:
/// the double point is within 2^-32 (|q - p| + |s u|) of the exact one.
/// Otherwise (nearly parallel lines: a straight piece whose inner control
/// points were rounded, a net row almost along its column) it is constructed
/// exactly.
inline bool intersection_vouched(const Vec2<double>& u, const Vec2<double>& v) {
  const double a = u.x * v.y, b = u.y * v.x;
  return std::fabs(a - b) > 0x1p-16 * (std::fabs(a) + std::fabs(b));
}

/// The intersection of p + s u and q + t v constructed exactly from the
/// doubles and rounded to nearest (counted). Precondition: not parallel.
Vec2<double> exact_intersection(const Vec2<double>& p, const Vec2<double>& u, const Vec2<double>& q,
                                const Vec2<double>& v);

/// The double point as a rational, for messages: "(x, y)" with round-trip digits.
std::string point_string(const Vec2<double>& p);

/// The det J certificate (verify/jacobian_bound.hpp, BG App. A.1; RBG: the
/// sign of W^3 det J) of one element net in doubles, `weights` null for a
/// polynomial net: +1 certified regular, -1 certified irregular (a corner
/// coefficient <= 0), 0 undecided. `where` receives what was measured.
int det_certificate(const Vec2<double>* net, const double* weights, int n, std::string& where);

/// The highest degree at which the mesher asks for det_certificate(): its
/// cost grows steeply with the degree (about 30 s per element at degree
/// 160); above it, the construction's premise alone (bguard verify decides).
constexpr int kMaxCertifiedDegree = 24;
/// The same for an exact net.
int det_certificate(const Vec2<Rational>* net, const Rational* weights, int n, std::string& where);
/// The same for the exact backend's numbers (converted to the mesh's rationals).
int det_certificate(const Vec2<InlineRational>* net, const InlineRational* weights, int n, std::string& where);

}  // namespace float_fallback
}  // namespace bguard
