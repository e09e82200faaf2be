// Filtered exact predicates of both backends (see exact_backend.hpp,
// float_backend.hpp). Every call counts as an invocation; every call the
// filter cannot decide counts as an exact fallback.
#include <CGAL/Interval_nt.h>
#include <CGAL/mpq_class.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "backends/envelope_intersection.hpp"
#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/double_filter.hpp"
#include "backends/predicate_stats.hpp"

namespace bguard {

namespace {
using double_filter::filtered_sign;

int sign_of(const Rational& v) { return sgn(v); }
int sign_of(const InlineRational& v) { return v.sign(); }

using I = CGAL::Interval_nt<false>;

I interval(const InlineRational& q) { return I(q.interval()); }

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


}  // namespace

// Exact signs of small polynomial expressions in doubles without GMP, by
// error-free transformations (Dekker/Knuth TwoSum, FMA TwoProduct) and a
// non-overlapping expansion (Shewchuk's Grow-Expansion): the sign of the
// expansion is the sign of its most significant non-zero term. Valid while no
// product overflows or underflows; callers check magnitudes first and use GMP
// outside that range.
struct Expansion {
  double h[40];
  int m = 0;
  void add(double b) {  // Grow-Expansion: h + b, exactly
    double q = b;
    int k = 0;
    for (int i = 0; i < m; ++i) {
      const double s = q + h[i];
      const double bv = s - q;
      const double err = (q - (s - bv)) + (h[i] - bv);
      if (err != 0) h[k++] = err;
      q = s;
    }
    h[k++] = q;
    m = k;
  }
  void add_product(double a, double b) {  // a*b = p + e exactly (FMA)
    const double p = a * b;
    add(std::fma(a, b, -p));
    add(p);
  }
  int sign() const {
    for (int i = m - 1; i >= 0; --i)
      if (h[i] != 0) return h[i] > 0 ? 1 : -1;
    return 0;
  }
};

/// Inputs whose products are safe for the expansion path: no overflow, no
/// gradual underflow of any partial product or rounding error term.
bool expansion_safe(std::initializer_list<double> v) {
  for (double x : v) {
    const double a = std::fabs(x);
    if (!(a < 1e150) || (a != 0 && a < 1e-140)) return false;
  }
  return true;
}

// --- exact backend ---------------------------------------------------------

std::pair<double, double> ExactBackend::to_interval(const FT& v) { return v.interval(); }

namespace {

/// Exact signs for the exact backend's numbers that are exactly doubles (the
/// short choices' dyadics, issue 10): the float backend's semi-static filter
/// (Shewchuk's bound), then the exact expansion; 2 when a number is not a
/// double or the expansion's range is left (then the interval filter and
/// rational arithmetic decide). No FPU rounding-mode switch, no division.
template <std::size_t N>
bool as_doubles(const std::array<const InlineRational*, N>& in, std::array<double, N>& out) {
  for (std::size_t i = 0; i < N; ++i)
    if (!in[i]->exact_double(out[i])) return false;
  return true;
}

/// Sign of a*b - c*d (sign_ab_cd) or a*b + c*d (sum), exactly, or 2.
int sign_two_products(double a, double b, double c, double d, bool sum, PredicateStats& st) {
  const double l = a * b, r = sum ? -(c * d) : c * d;
  if (const int s = filtered_sign(l, r); s != 2) return s;
  if (!expansion_safe({a, b, c, d})) return 2;
  ++st.exact_fallbacks;
  Expansion e;
  e.add_product(a, b);
  e.add_product(sum ? c : -c, d);
  return e.sign();
}

/// Sign of (a - b) x v for doubles, exactly, or 2 (orient2d's bound covers it:
/// one factor of each product is a rounded difference, the other exact).
int sign_cross_diff_doubles(double ax, double ay, double bx, double by, double vx, double vy, PredicateStats& st) {
  const double l = (ax - bx) * vy, r = (ay - by) * vx;
  if (const int s = filtered_sign(l, r); s != 2) return s;
  if (!expansion_safe({ax, ay, bx, by, vx, vy})) return 2;
  ++st.exact_fallbacks;
  Expansion e;
  e.add_product(ax, vy);
  e.add_product(-bx, vy);
  e.add_product(-ay, vx);
  e.add_product(by, vx);
  return e.sign();
}

/// Sign of (q - p) x (r - p) for doubles, exactly, or 2 (Shewchuk's orient2d bound).
int sign_orientation_doubles(double px, double py, double qx, double qy, double rx, double ry, PredicateStats& st) {
  const double l = (qx - px) * (ry - py), r = (qy - py) * (rx - px);
  if (const int s = filtered_sign(l, r); s != 2) return s;
  if (!expansion_safe({px, py, qx, qy, rx, ry})) return 2;
  ++st.exact_fallbacks;
  Expansion e;  // qx ry - qx py - px ry - qy rx + qy px + py rx
  e.add_product(qx, ry);
  e.add_product(-qx, py);
  e.add_product(-px, ry);
  e.add_product(-qy, rx);
  e.add_product(qy, px);
  e.add_product(py, rx);
  return e.sign();
}

}  // namespace

int ExactBackend::sign_cross(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  if (std::array<double, 4> d; as_doubles<4>({&u.x, &u.y, &v.x, &v.y}, d))
    if (const int s = sign_two_products(d[0], d[3], d[1], d[2], false, st); s != 2) return s;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const int s = certain_sign(interval(u.x) * interval(v.y) - interval(u.y) * interval(v.x));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of(u.x * v.y - u.y * v.x);
}

int ExactBackend::sign_dot(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  if (std::array<double, 4> d; as_doubles<4>({&u.x, &u.y, &v.x, &v.y}, d))
    if (const int s = sign_two_products(d[0], d[2], d[1], d[3], true, st); s != 2) return s;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const int s = certain_sign(interval(u.x) * interval(v.x) + interval(u.y) * interval(v.y));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of(u.x * v.x + u.y * v.y);
}

int ExactBackend::orientation(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
  auto& st = predicate_stats();
  ++st.invocations;
  if (std::array<double, 6> d; as_doubles<6>({&p.x, &p.y, &q.x, &q.y, &r.x, &r.y}, d))
    if (const int s = sign_orientation_doubles(d[0], d[1], d[2], d[3], d[4], d[5], st); s != 2) return s;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const I px = interval(p.x), py = interval(p.y);
    const int s = certain_sign((interval(q.x) - px) * (interval(r.y) - py) - (interval(q.y) - py) * (interval(r.x) - px));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x));
}

int ExactBackend::sign_cross_diff(const Vec2<FT>& a, const Vec2<FT>& b, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.invocations;
  if (std::array<double, 6> d; as_doubles<6>({&a.x, &a.y, &b.x, &b.y, &v.x, &v.y}, d))
    if (const int s = sign_cross_diff_doubles(d[0], d[1], d[2], d[3], d[4], d[5], st); s != 2) return s;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const int s = certain_sign((interval(a.x) - interval(b.x)) * interval(v.y) - (interval(a.y) - interval(b.y)) * interval(v.x));
    if (s != 2) return s;
  }
  ++st.exact_fallbacks;
  return sign_of((a.x - b.x) * v.y - (a.y - b.y) * v.x);
}

// --- float backend ---------------------------------------------------------

int FloatBackend::sign_cross_exact(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.exact_fallbacks;
  if (expansion_safe({u.x, u.y, v.x, v.y})) {
    Expansion e;
    e.add_product(u.x, v.y);
    e.add_product(-u.y, v.x);
    return e.sign();
  }
  return sign_of(Rational(exact(u.x) * exact(v.y) - exact(u.y) * exact(v.x)));
}

int FloatBackend::sign_dot_exact(const Vec2<FT>& u, const Vec2<FT>& v) {
  auto& st = predicate_stats();
  ++st.exact_fallbacks;
  if (expansion_safe({u.x, u.y, v.x, v.y})) {
    Expansion e;
    e.add_product(u.x, v.x);
    e.add_product(u.y, v.y);
    return e.sign();
  }
  return sign_of(Rational(exact(u.x) * exact(v.x) + exact(u.y) * exact(v.y)));
}

int FloatBackend::orientation_exact(const Vec2<FT>& p, const Vec2<FT>& q, const Vec2<FT>& r) {
  auto& st = predicate_stats();
  ++st.exact_fallbacks;
  if (expansion_safe({p.x, p.y, q.x, q.y, r.x, r.y})) {
    // (q - p) x (r - p) = qx ry - qx py - px ry - qy rx + qy px + py rx (the px py terms cancel).
    Expansion e;
    e.add_product(q.x, r.y);
    e.add_product(-q.x, p.y);
    e.add_product(-p.x, r.y);
    e.add_product(-q.y, r.x);
    e.add_product(q.y, p.x);
    e.add_product(p.y, r.x);
    return e.sign();
  }
  const Rational px = exact(p.x), py = exact(p.y);
  return sign_of(Rational((exact(q.x) - px) * (exact(r.y) - py) - (exact(q.y) - py) * (exact(r.x) - px)));
}

// --- envelope filter -------------------------------------------------------

namespace {
bool all_strictly_right(const std::array<double, 4>& a, const std::array<double, 4>& b, const EnvelopeIntervals& q) {
  const I ax(a[0], a[1]), ay(a[2], a[3]), ex = I(b[0], b[1]) - ax, ey = I(b[2], b[3]) - ay;
  for (const auto& v : q.v) {
    const I o = ex * (I(v[2], v[3]) - ay) - ey * (I(v[0], v[1]) - ax);
    if (!(o.sup() < 0)) return false;
  }
  return true;
}
}  // namespace

bool certainly_separated(const EnvelopeIntervals& p, const EnvelopeIntervals& q) {
  CGAL::Protect_FPU_rounding<true> guard;
  for (const auto* e : {&p, &q}) {
    const EnvelopeIntervals& other = e == &p ? q : p;
    const std::size_t m = e->v.size();
    for (std::size_t i = 0; i < m; ++i)
      if (all_strictly_right(e->v[i], e->v[(i + 1) % m], other)) return true;
  }
  return false;
}

static_assert(Backend<ExactBackend>);
static_assert(Backend<FloatBackend>);

}  // namespace bguard
