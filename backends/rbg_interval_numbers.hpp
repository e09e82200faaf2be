// A first try of the rounding backends' filtered placements in plain
// intervals (RBG Sec. 3.3's tip base, App. A's placement; construction_rbg.hpp,
// rbg_appendix_placement.hpp).
//
// LazyNumbers (lazy_numbers.hpp) computes every operation in double
// intervals and records it, so that an undecided comparison can evaluate the
// expressions it depends on in GMP numbers. Recording costs an allocation
// and reference counting per operation; for a rounding backend, whose result
// is only read approximately, it was most of the filtered tip base (9.5 % of
// rbg/float on rational D, callgrind). IntervalNumbers computes the same
// intervals without recording them: CGAL::Interval_nt, the same operations
// in the same order as Lazy_exact_nt's approximations (Lazy_exact_nt's
// approximation of a + b is a.approx() + b.approx(), likewise for -, *, /,
// abs and constants). As long as every comparison is decided by these
// intervals, LazyNumbers evaluates nothing exactly either (an exact
// evaluation happens only for an undecided comparison, and it is what
// tightens a lazy number's interval), so both take the same decisions on the
// same intervals and LazyNumbers::approx() reads the same midpoints. The
// first comparison (or approx()) that the intervals do not decide throws
// Undecided, and the caller repeats the computation with LazyNumbers: the
// same results in every case, only faster when nothing is undecided.
//
// IntervalNumbers models rbg::PlacementNumbers (rbg_appendix_placement.hpp)
// and what tip_base() needs (construction_rbg.hpp); it is no Backend.
#pragma once

#include <CGAL/Interval_nt.h>
#include <algorithm>
#include <cmath>

#include "backends/lazy_numbers.hpp"
#include "core/vec2.hpp"

namespace bguard {

struct IntervalNumbers {
  /// Interval_nt<true> protects the rounding mode per operation, as every
  /// Lazy_exact_nt operation does for its approximation (the results are the
  /// same as in one protected block), so that code between the operations
  /// runs with the usual rounding.
  using FT = CGAL::Interval_nt<true>;
  static constexpr const char* name = "interval";

  /// A decision (or a read) the intervals do not settle: repeat with LazyNumbers.
  struct Undecided {};

  static int certain(CGAL::Uncertain<CGAL::Sign> s) {
    if (!CGAL::is_certain(s)) throw Undecided{};
    return int(CGAL::get_certain(s));
  }
  static int sign(const FT& a) { return certain(CGAL::sign(a)); }
  static int compare(const FT& a, const FT& b) {
    const CGAL::Uncertain<CGAL::Comparison_result> c = CGAL::compare(a, b);
    if (!CGAL::is_certain(c)) throw Undecided{};
    return int(CGAL::get_certain(c));
  }
  static int sign_dot(const Vec2<FT>& u, const Vec2<FT>& v) { return sign(dot(u, v)); }
  static int sign_cross(const Vec2<FT>& u, const Vec2<FT>& v) { return sign(cross(u, v)); }
  static int orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
    return sign_cross(q - p, r - p);
  }
  /// LazyNumbers::norm(): abs, abs, add.
  static FT norm(const Vec2<FT>& v) { return FT(CGAL::abs(v.x) + CGAL::abs(v.y)); }

  static FT of(double d) { return FT(d); }
  static Vec2<FT> of(const Vec2<double>& v) { return {of(v.x), of(v.y)}; }

  /// LazyNumbers::approx() where it reads the interval's midpoint (the
  /// interval within its relative precision); otherwise LazyNumbers would
  /// evaluate exactly: Undecided.
  static double approx(const FT& a) {
    const double lo = a.inf(), hi = a.sup();
    if (hi - lo <= LazyNumbers::kRelativePrecision * std::max(std::fabs(lo), std::fabs(hi))) return lo + (hi - lo) / 2;
    throw Undecided{};
  }
};

}  // namespace bguard
