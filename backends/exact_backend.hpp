// The `exact` backend: exact rationals throughout, 1-norm so that every
// operation of the algorithm is rational (BG Sec. 3.7, "Numerical
// Considerations"). The numbers are InlineRational (core/inline_rational.hpp:
// 128-bit fractions inline, GMP beyond), the same canonical values as GMP's
// mpq_class at a fraction of its cost for the short numbers the short free
// choices make. Predicates are exact by construction; an interval filter
// (CGAL::Interval_nt on each number's enclosing interval) answers most of
// them without exact arithmetic.
#pragma once

#include <utility>

#include "backends/backend_concept.hpp"
#include "core/inline_rational.hpp"

namespace bguard {

struct ExactBackend {
  using FT = InlineRational;
  /// The number type of the finished mesh (core/mesh.hpp): GMP rationals,
  /// which io/ and verify/ read; converted once, when the mesh is assembled.
  using MeshFT = Rational;
  static MeshFT to_mesh(const FT& v) { return v.rational(); }
  /// The same into an existing mesh number (no temporaries: assemble() converts every coordinate).
  static void to_mesh(const FT& v, MeshFT& out) { v.assign_to(out); }
  static constexpr const char* name = "exact";

  static FT from_rational(const Rational& q) { return q; }
  static Rational to_rational(const FT& v) { return v.rational(); }
  static bool is_finite(const FT&) { return true; }
  static FT norm(const Vec2<FT>& v) { return l1_norm(v); }
  /// An enclosing interval [lo, hi] in doubles (for bounding boxes and filters).
  static std::pair<double, double> to_interval(const FT& v);

  /// A number strictly between a < b, chosen to be short: the simplest
  /// rational in (a, b) (any separating choice is valid where the paper
  /// leaves it free, e.g. the line L of Sec. 3.3.1); small numbers keep the
  /// later constructions cheap.
  static FT between(const FT& a, const FT& b) { return FT::simplest_between(a, b); }

  /// Exact constructions resolve any envelope height.
  static bool resolves(double, double) { return true; }

  /// Sub-curves are exact: nothing to keep beside the control points.
  struct CurveCompanion {};
  static Poly<FT> curve_points(const Poly<Rational>& exact, CurveCompanion&) {
    Poly<FT> c;
    c.reserve(exact.size());
    for (const auto& p : exact) c.push_back({FT(p.x), FT(p.y)});
    return c;
  }
  static std::pair<Poly<FT>, Poly<FT>> bisect_curve(const Poly<FT>& c, const CurveCompanion&, CurveCompanion&,
                                                    CurveCompanion&) {
    return bisect(c);
  }

  static int sign_cross(const Vec2<FT>& u, const Vec2<FT>& v);
  static int sign_dot(const Vec2<FT>& u, const Vec2<FT>& v);
  static int orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r);
  /// Sign of (a - b) x v, without constructing a - b unless the filter fails.
  static int sign_cross_diff(const Vec2<FT>& a, const Vec2<FT>& b, const Vec2<FT>& v);
  static int compare(const FT& a, const FT& b) { return FT::compare(a, b); }
};

}  // namespace bguard
