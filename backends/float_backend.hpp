// The `float` backend: double coordinates for every constructed point (control
// points, guards, mesh points), exact predicates for every orientation and
// intersection decision (BG Sec. 3.7, the paper's "Float" version). Predicates
// use a static error-bound filter (Shewchuk's orient2d bound) with an exact
// GMP fallback on the double inputs. The norm is the same 1-norm as in the
// exact backend, so both backends run the same construction and differ only in
// rounding (a differential test compares them).
//
// Sub-curves (Sec. 3.2) are the one construction done better than by plain
// double de Casteljau: the paper notes (Sec. 3.7) that rounding in repeated
// bisection can make sub-curves violate the input assumptions; here every
// piece's control points are the exact restriction of the input curve,
// correctly rounded (nearest double), so the error is at most half an ulp at
// any depth and a piece depends only on its interval, not on how it was
// reached. A float mesh's curve edges are therefore certifiable as exactly the
// rounded input restriction (`bguard verify --conformance rounded`).
#pragma once

#include <cmath>
#include <utility>

#include "backends/backend_concept.hpp"
#include "backends/double_filter.hpp"
#include "backends/predicate_stats.hpp"

namespace bguard {

struct FloatBackend {
  using FT = double;
  using MeshFT = double;  ///< the finished mesh's number type (exact_backend.hpp)
  static MeshFT to_mesh(const FT& v) { return v; }
  static void to_mesh(const FT& v, MeshFT& out) { out = v; }
  static constexpr const char* name = "float";

  static FT from_rational(const Rational& q) { return nearest_double(q); }
  static Rational to_rational(const FT& v) { return rational_from_double(v); }
  static bool is_finite(const FT& v) { return std::isfinite(v); }
  static FT norm(const Vec2<FT>& v) { return std::fabs(v.x) + std::fabs(v.y); }
  static std::pair<double, double> to_interval(const FT& v) { return {v, v}; }

  /// A number strictly between a < b (the midpoint; may round onto an end
  /// in degenerate cases, which the self-check then reports).
  static FT between(const FT& a, const FT& b) { return 0.5 * a + 0.5 * b; }

  /// Whether an envelope of height `height`, whose points have coordinates
  /// along its normal of magnitude up to `magnitude`, is above the resolution
  /// of doubles: 2^-46 relative, about 64 ulps. Below it, guards are placed at ulp granularity and bisection
  /// cannot separate envelopes any more (step 2 fails with that reason).
  static bool resolves(double height, double magnitude) { return height > magnitude * 0x1p-46; }

  /// The exact control points of a piece whose doubles are rounded; empty
  /// when the doubles are the exact values (always so on lattice data).
  struct CurveCompanion {
    Poly<Rational> exact;
  };
  /// Nearest doubles of `exact`; keeps `exact` in `out` unless all are exact.
  static Poly<FT> curve_points(const Poly<Rational>& exact, CurveCompanion& out);
  /// Halves at t = 1/2, correctly rounded from the exact halves. Double de
  /// Casteljau is used when it is error-free (checked by TwoSum), the exact
  /// halves otherwise.
  static std::pair<Poly<FT>, Poly<FT>> bisect_curve(const Poly<FT>& c, const CurveCompanion& cc,
                                                    CurveCompanion& left, CurveCompanion& right);

  // The exact predicates: the semi-static filter inline (most calls end
  // there; one call into predicates.cpp each was 9 % of rbg/float on rational
  // C), the exact evaluation (expansions, else GMP) out of line.
  static int sign_cross(const Vec2<FT>& u, const Vec2<FT>& v) {
    ++predicate_stats().invocations;
    if (const int s = double_filter::filtered_sign(u.x * v.y, u.y * v.x); s != 2) return s;
    return sign_cross_exact(u, v);
  }
  static int sign_dot(const Vec2<FT>& u, const Vec2<FT>& v) {
    ++predicate_stats().invocations;
    if (const int s = double_filter::filtered_sign(u.x * v.x, -(u.y * v.y)); s != 2) return s;  // a + b
    return sign_dot_exact(u, v);
  }
  static int orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
    ++predicate_stats().invocations;
    if (const int s = double_filter::filtered_sign((q.x - p.x) * (r.y - p.y), (q.y - p.y) * (r.x - p.x)); s != 2)
      return s;
    return orientation_exact(p, q, r);
  }
  static int sign_cross_exact(const Vec2<FT>& u, const Vec2<FT>& v);
  static int sign_dot_exact(const Vec2<FT>& u, const Vec2<FT>& v);
  static int orientation_exact(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r);
  static int compare(const FT& a, const FT& b) { return a < b ? -1 : (a > b ? 1 : 0); }
};

}  // namespace bguard
