// Filtered exact predicates of both backends (see exact_backend.hpp,
// float_backend.hpp). Every call counts as an invocation; every call the
// filter cannot decide counts as an exact fallback.
#include <CGAL/Interval_nt.h>
#include <CGAL/mpq_class.h>

#include <cmath>
#include <stdexcept>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/predicate_stats.hpp"

namespace bguard {

namespace {

int sign_of(const Rational& v) { return sgn(v); }

using I = CGAL::Interval_nt<false>;

I interval(const Rational& q) { return I(CGAL::to_interval(q)); }

/// Sign of an interval, or 2 when it contains zero but is not exactly zero.
int certain_sign(const I& v) {
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  return 2;
}

Rational exact(double v) {
  if (!std::isfinite(v)) throw std::domain_error("non-finite coordinate in a float-backend predicate");
  return rational_from_double(v);
}

// Below this magnitude a product may have lost bits to gradual underflow,
// which the relative error bound does not cover: decide exactly instead.
constexpr double kUnderflowGuard = 1e-290;

// Error bounds for expressions of exact double inputs evaluated in double
// (Shewchuk 1997, "Adaptive precision floating-point arithmetic"): for
// a*b - c*d the computed value errs by at most (3u + 16u^2)(|ab| + |cd|) with
// u = 2^-53; orient2d on differences of inputs has the same bound ccwerrboundA.
constexpr double kU = 1.1102230246251565e-16;  // 2^-53
constexpr double kTwoProductBound = (3.0 + 16.0 * kU) * kU;

}  // namespace

// --- exact backend ---------------------------------------------------------

std::pair<double, double> ExactBackend::to_interval(const FT& v) { return CGAL::to_interval(v); }

int ExactBackend::sign_cross(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const int s = certain_sign(interval(u.x) * interval(v.y) - interval(u.y) * interval(v.x));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of(Rational(u.x * v.y - u.y * v.x));
}

int ExactBackend::sign_dot(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const int s = certain_sign(interval(u.x) * interval(v.x) + interval(u.y) * interval(v.y));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of(Rational(u.x * v.x + u.y * v.y));
}

int ExactBackend::orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
  auto& st = predicate_stats();
  ++st.invocations;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const I px = interval(p.x), py = interval(p.y);
    const int s = certain_sign((interval(q.x) - px) * (interval(r.y) - py) - (interval(q.y) - py) * (interval(r.x) - px));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of(Rational((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x)));
}

// --- float backend ---------------------------------------------------------

int FloatBackend::sign_cross(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  const double a = u.x * v.y, b = u.y * v.x;
  const double det = a - b;
  const double bound = kTwoProductBound * (std::fabs(a) + std::fabs(b));
  if (bound > kUnderflowGuard && std::isfinite(bound)) {
    if (det > bound) return 1;
    if (-det > bound) return -1;
  }
  ++st.exact_fallbacks;
  return sign_of(Rational(exact(u.x) * exact(v.y) - exact(u.y) * exact(v.x)));
}

int FloatBackend::sign_dot(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  const double a = u.x * v.x, b = u.y * v.y;
  const double dot = a + b;
  const double bound = kTwoProductBound * (std::fabs(a) + std::fabs(b));
  if (bound > kUnderflowGuard && std::isfinite(bound)) {
    if (dot > bound) return 1;
    if (-dot > bound) return -1;
  }
  ++st.exact_fallbacks;
  return sign_of(Rational(exact(u.x) * exact(v.x) + exact(u.y) * exact(v.y)));
}

int FloatBackend::orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
  auto& st = predicate_stats();
  ++st.invocations;
  const double left = (q.x - p.x) * (r.y - p.y), right = (q.y - p.y) * (r.x - p.x);
  const double det = left - right;
  const double bound = kTwoProductBound * (std::fabs(left) + std::fabs(right));
  if (bound > kUnderflowGuard && std::isfinite(bound)) {
    if (det > bound) return 1;
    if (-det > bound) return -1;
  }
  ++st.exact_fallbacks;
  const Rational px = exact(p.x), py = exact(p.y);
  return sign_of(Rational((exact(q.x) - px) * (exact(r.y) - py) - (exact(q.y) - py) * (exact(r.x) - px)));
}

static_assert(Backend<ExactBackend>);
static_assert(Backend<FloatBackend>);

}  // namespace bguard
