// Exact checks of the input assumptions (a), (b), (c) of BG 2020 Sec. 3.1.
//
// Arithmetic: every predicate is a sign of a polynomial expression in exact
// rational data. It is first evaluated in interval arithmetic
// (CGAL::Interval_nt<false> under one upward-rounding scope for the whole
// check); only when an interval contains 0 it is re-evaluated with mpq_class.
// Interval control points of sub-curves are obtained by interval de Casteljau
// and therefore always contain the exact ones, so certified interval answers
// are exact answers.
#include "core/input_checks.hpp"
#include "core/inline_rational.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/mpq_class.h>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "core/bezier.hpp"

namespace bguard {

const char* to_string(ViolationKind k) {
  switch (k) {
    case ViolationKind::irregular: return "irregular";
    case ViolationKind::zero_angle_corner: return "zero_angle_corner";
    case ViolationKind::intersection: return "intersection";
  }
  return "?";
}

namespace {

using I = CGAL::Interval_nt<false>;  // requires the upward-rounding scope below
using Q = Rational;
template <class FT> using V = Vec2<FT>;

I to_i(const Q& q) {
  // Most input numbers are doubles (file coordinates, their bisections):
  // a dyadic with a numerator of at most 53 bits is exactly the double GMP
  // converts it to, a point interval. Otherwise CGAL's enclosure (MPFR,
  // about ten times the cost).
  const mpz_srcptr num = q.get_num_mpz_t(), den = q.get_den_mpz_t();
  const std::size_t den_bits = mpz_sizeinbase(den, 2);
  if (mpz_sizeinbase(num, 2) <= 53 && den_bits <= 1000 && mpz_scan1(den, 0) == den_bits - 1) {
    const double d = mpq_get_d(q.get_mpq_t());
    return I(d, d);
  }
  // Not a double (a dyadic with more than 53 significant bits, or not
  // dyadic) unless an integer with trailing zeros: the enclosure of
  // consecutive doubles, as CGAL's, from mpq_get_d (a tenth of the cost;
  // rational input's homogeneous points are all such products).
  if (mpz_cmp_ui(den, 1) != 0 || mpz_scan1(num, 0) == 0) {
    const auto p = truncation_interval(q);
    return I(p.first, p.second);
  }
  const auto p = CGAL::to_interval(q);
  return I(p.first, p.second);
}
Poly<I> to_i(const Poly<Q>& c) {
  Poly<I> out;
  out.reserve(c.size());
  for (const auto& p : c) out.push_back({to_i(p.x), to_i(p.y)});
  return out;
}

// ---------------------------------------------------------------- tri-state signs
// kUnknown: the interval filter cannot decide (never returned for exact types).
constexpr int kUnknown = 2;
int sgn(const I& v) {
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  return kUnknown;
}
int sgn_q(const Q& q) { return ::sgn(q); }
template <class FT> int s(const FT& v) {
  if constexpr (std::is_same_v<FT, Q>) return sgn_q(v);
  else return sgn(v);
}

enum class Tri { no, yes, unknown };

/// Is x inside the closed sector from lo counter-clockwise to hi (angle < pi,
/// or lo, hi parallel with the same sense)?
template <class FT>
Tri in_sector(const V<FT>& x, const V<FT>& lo, const V<FT>& hi) {
  const int c1 = s(cross(lo, x)), c2 = s(cross(x, hi));
  if (c1 == kUnknown || c2 == kUnknown) return Tri::unknown;
  if (c1 < 0 || c2 < 0) return Tri::no;
  // cross == 0 admits x = -lo / -hi; exclude the opposite sense.
  if (c1 == 0) {
    const int d = s(dot(lo, x));
    if (d == kUnknown) return Tri::unknown;
    if (d <= 0) return Tri::no;
  }
  if (c2 == 0) {
    const int d = s(dot(x, hi));
    if (d == kUnknown) return Tri::unknown;
    if (d <= 0) return Tri::no;
  }
  return Tri::yes;
}

/// Do all vectors lie in one closed sector of angle < pi (equivalently, in an
/// open half-plane, Def. 3.1)? On yes, *lo / *hi are its bounding vectors.
/// Zero vectors: with skip_zero they are ignored (cone of a hull seen from a
/// point of it), otherwise they make the answer no (a zero control vector is
/// not guardable). All vectors zero: no.
template <class FT>
Tri sector_of(const std::vector<V<FT>>& vs, bool skip_zero, V<FT>* lo, V<FT>* hi) {
  // Indices, not values: comparing a vector with itself in interval
  // arithmetic gives cross = [-e, e], an avoidable filter failure.
  std::size_t first = vs.size();
  std::vector<char> zero(vs.size(), 0);
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const int sx = s(vs[i].x), sy = s(vs[i].y);
    if (sx == 0 && sy == 0) {
      if (!skip_zero) return Tri::no;
      zero[i] = 1;
      continue;
    }
    if ((sx == kUnknown || sx == 0) && (sy == kUnknown || sy == 0)) return Tri::unknown;
    if (first == vs.size()) first = i;
  }
  if (first == vs.size()) return Tri::no;
  std::size_t l = first, h = first;
  for (std::size_t i = first + 1; i < vs.size(); ++i) {
    if (zero[i]) continue;
    const int c1 = s(cross(vs[h], vs[i]));
    if (c1 == kUnknown) return Tri::unknown;
    if (c1 > 0) h = i;
    const int c2 = s(cross(vs[i], vs[l]));
    if (c2 == kUnknown) return Tri::unknown;
    if (c2 > 0) l = i;
  }
  // Verify: the incremental extremes are right iff the set spans < pi.
  if (l != h) {
    const int c = s(cross(vs[l], vs[h]));
    if (c == kUnknown) return Tri::unknown;
    if (c < 0) return Tri::no;
    if (c == 0) {
      const int d = s(dot(vs[l], vs[h]));
      if (d == kUnknown) return Tri::unknown;
      if (d <= 0) return Tri::no;
    }
  }
  for (std::size_t i = 0; i < vs.size(); ++i) {
    if (zero[i] || i == l || i == h) continue;
    const Tri t = in_sector(vs[i], vs[l], vs[h]);
    if (t != Tri::yes) return t;
  }
  *lo = vs[l];
  *hi = vs[h];
  return Tri::yes;
}

/// Two sectors (each < pi) intersect only in the origin?
template <class FT>
Tri sectors_disjoint(const V<FT>& la, const V<FT>& ha, const V<FT>& lb, const V<FT>& hb) {
  bool unknown = false;
  for (const Tri t : {in_sector(lb, la, ha), in_sector(hb, la, ha), in_sector(la, lb, hb), in_sector(ha, lb, hb)}) {
    if (t == Tri::yes) return Tri::no;
    if (t == Tri::unknown) unknown = true;
  }
  return unknown ? Tri::unknown : Tri::yes;
}

template <class FT>
std::vector<V<FT>> control_vectors_of(const Poly<FT>& e) {
  return control_vectors(e);
}

// ---------------------------------------------------------------- curve data
/// One input curve restricted to [t_start, t_end], exactly. Homogeneous form
/// for rational curves: hxy[i] = w_i * p_i, hw[i] = (w_i, 0) so that the
/// Vec2-based de Casteljau of core/bezier.hpp applies to the weights too.
struct CurveData {
  bool rational = false;
  Poly<Q> e;         ///< Euclidean control points
  Poly<Q> hxy, hw;   ///< homogeneous (rational only)
  bool irregular = false;
  long v0 = -1, v1 = -1;  ///< vertex ids of the two endpoints
};

Poly<Q> euclid(const Poly<Q>& hxy, const Poly<Q>& hw) {
  Poly<Q> e(hxy.size());
  for (std::size_t i = 0; i < hxy.size(); ++i) e[i] = {Q(hxy[i].x / hw[i].x), Q(hxy[i].y / hw[i].x)};
  return e;
}
Poly<I> euclid(const Poly<I>& hxy, const Poly<I>& hw) {
  Poly<I> e(hxy.size());
  for (std::size_t i = 0; i < hxy.size(); ++i) e[i] = {hxy[i].x / hw[i].x, hxy[i].y / hw[i].x};
  return e;
}

/// A sub-curve [lo, hi] of a curve. Interval control points always; exact ones
/// on demand (shared by copies).
struct Piece {
  int curve = 0;
  Q lo, hi;
  long tag0 = -1, tag1 = -1;  ///< shared-point tags of the two ends (-1: none), see check (c)
  int depth = 0;
  Poly<I> e, hxy, hw;
  std::shared_ptr<const Poly<Q>> ex, exy, exw;  ///< exact Euclidean / homogeneous
  /// The exact Euclidean points relative to a double origin near the piece,
  /// in intervals (local_frame()); created with ex, filled on first use and
  /// shared by the copies of the piece.
  struct LocalFrame {
    bool ready = false;
    double ox = 0, oy = 0;
    Poly<I> pts;
  };
  std::shared_ptr<LocalFrame> local;
  double box[4] = {0, 0, 0, 0};                 ///< xmin, ymin, xmax, ymax (outward rounded)
  double ext = 0;  ///< size of the box; from the exact points when known (boxes of exact points are >= 1 ulp)
  double extent() const { return ext; }
  void update_box() {
    box[0] = box[1] = HUGE_VAL;
    box[2] = box[3] = -HUGE_VAL;
    for (const auto& p : e) {
      box[0] = std::min(box[0], p.x.inf());
      box[1] = std::min(box[1], p.y.inf());
      box[2] = std::max(box[2], p.x.sup());
      box[3] = std::max(box[3], p.y.sup());
    }
    ext = std::max(box[2] - box[0], box[3] - box[1]);
    if (ex) {
      Q x0 = (*ex)[0].x, x1 = x0, y0 = (*ex)[0].y, y1 = y0;
      for (const auto& q : *ex) {
        if (q.x < x0) x0 = q.x;
        if (q.x > x1) x1 = q.x;
        if (q.y < y0) y0 = q.y;
        if (q.y > y1) y1 = q.y;
      }
      ext = std::max(to_double(Q(x1 - x0)), to_double(Q(y1 - y0)));
    }
  }
};

struct Ctx {
  const CurveSet& set;
  const InputCheckOptions& opt;
  InputCheckStats st;
  std::vector<CurveData> cd;
  std::vector<Violation> out;
  bool full() const { return out.size() >= opt.max_violations; }
};

void make_exact(const Ctx& cx, Piece& p) {  // defined before split()
  if (p.ex) return;
  const CurveData& c = cx.cd[p.curve];
  if (!c.rational) {
    p.ex = std::make_shared<Poly<Q>>(restrict_to(c.e, p.lo, p.hi));
  } else {
    auto xy = std::make_shared<Poly<Q>>(restrict_to(c.hxy, p.lo, p.hi));
    auto w = std::make_shared<Poly<Q>>(restrict_to(c.hw, p.lo, p.hi));
    p.ex = std::make_shared<Poly<Q>>(euclid(*xy, *w));
    p.exy = xy;
    p.exw = w;
  }
  p.local = std::make_shared<Piece::LocalFrame>();
  // Tight intervals from the exact values.
  p.e = to_i(*p.ex);
  if (c.rational) {
    p.hxy = to_i(*p.exy);
    p.hw = to_i(*p.exw);
  }
  p.update_box();
}

Piece root_piece(const Ctx& cx, int curve) {
  Piece p;
  p.curve = curve;
  p.lo = 0;
  p.hi = 1;
  // Exact control points stay lazy (make_exact): the interval filter decides
  // almost everything for curves in general position.
  const CurveData& c = cx.cd[curve];
  p.e = to_i(c.e);
  if (c.rational) {
    p.hxy = to_i(c.hxy);
    p.hw = to_i(c.hw);
  }
  p.update_box();
  return p;
}

/// Largest interval width among the Euclidean control points.
double max_width(const Piece& p) {
  double w = 0;
  for (const auto& q : p.e) w = std::max({w, q.x.sup() - q.x.inf(), q.y.sup() - q.y.inf()});
  return w;
}

/// Bisection at 1/2 (exact when the parent is exact, else in intervals).
/// Interval de Casteljau adds rounding width every level; once the widths are
/// no longer small against the piece itself (1/64 of its box), the piece
/// switches to exact control points, so boxes keep shrinking (and budgets in
/// terms of piece size stay meaningful).
std::pair<Piece, Piece> split(const Ctx& cx, Piece& p) {
  if (!p.ex && max_width(p) * 64 > p.extent()) make_exact(cx, p);
  Piece a, b;
  a.curve = b.curve = p.curve;
  a.lo = p.lo;
  b.hi = p.hi;
  a.hi = b.lo = Q((p.lo + p.hi) / 2);
  a.depth = b.depth = p.depth + 1;
  a.tag0 = p.tag0;
  b.tag1 = p.tag1;
  const bool rat = cx.cd[p.curve].rational;
  if (p.ex) {
    if (!rat) {
      auto [l, r] = bisect(*p.ex);
      a.ex = std::make_shared<Poly<Q>>(std::move(l));
      b.ex = std::make_shared<Poly<Q>>(std::move(r));
      a.e = to_i(*a.ex);
      b.e = to_i(*b.ex);
    } else {
      auto [lxy, rxy] = bisect(*p.exy);
      auto [lw, rw] = bisect(*p.exw);
      a.exy = std::make_shared<Poly<Q>>(std::move(lxy));
      b.exy = std::make_shared<Poly<Q>>(std::move(rxy));
      a.exw = std::make_shared<Poly<Q>>(std::move(lw));
      b.exw = std::make_shared<Poly<Q>>(std::move(rw));
      a.ex = std::make_shared<Poly<Q>>(euclid(*a.exy, *a.exw));
      b.ex = std::make_shared<Poly<Q>>(euclid(*b.exy, *b.exw));
      a.e = to_i(*a.ex);
      b.e = to_i(*b.ex);
      a.hxy = to_i(*a.exy);
      b.hxy = to_i(*b.exy);
      a.hw = to_i(*a.exw);
      b.hw = to_i(*b.exw);
    }
  } else if (!rat) {
    auto [l, r] = bisect(p.e);
    a.e = std::move(l);
    b.e = std::move(r);
  } else {
    auto [lxy, rxy] = bisect(p.hxy);
    auto [lw, rw] = bisect(p.hw);
    a.hxy = std::move(lxy);
    b.hxy = std::move(rxy);
    a.hw = std::move(lw);
    b.hw = std::move(rw);
    a.e = euclid(a.hxy, a.hw);
    b.e = euclid(b.hxy, b.hw);
  }
  if (a.ex) {
    a.local = std::make_shared<Piece::LocalFrame>();
    b.local = std::make_shared<Piece::LocalFrame>();
  }
  a.update_box();
  b.update_box();
  return {std::move(a), std::move(b)};
}

/// The local frame of an exact piece: its exact points minus the double
/// centre o of its box, rounded outward once. Interval coordinates of a
/// sub-curve deep in a subdivision are as wide as an ulp of the absolute
/// coordinates (~1e-14 for clip art 100 units across), which is larger than
/// the piece itself after ~45 bisections; relative to o they are an ulp of
/// the piece's own size, so the filter decides as long as the geometry is
/// decidable in double precision at the piece's scale.
const Piece::LocalFrame& local_frame(Piece& p) {
  Piece::LocalFrame& f = *p.local;
  if (f.ready) return f;
  f.ox = 0.5 * p.box[0] + 0.5 * p.box[2];
  f.oy = 0.5 * p.box[1] + 0.5 * p.box[3];
  const Q qx(f.ox), qy(f.oy);
  f.pts.clear();
  f.pts.reserve(p.ex->size());
  for (const auto& q : *p.ex) f.pts.push_back({to_i(Q(q.x - qx)), to_i(Q(q.y - qy))});
  f.ready = true;
  return f;
}

// ---------------------------------------------------------------- formatting
std::string curve_name(const CurveSet& set, long i) {
  std::string s = "curve " + std::to_string(i);
  const std::string& id = set.curves[i].id;
  if (!id.empty() && id != std::to_string(i)) s += " (id \"" + id + "\")";
  return s;
}
// Shortest round-trip text (std::to_chars: independent of the FPU rounding mode).
std::string num(double v) { return double_to_string(v); }
std::string point_str(double x, double y) { return "(" + num(x) + ", " + num(y) + ")"; }
std::string point_str(const V<Q>& p) { return point_str(to_double(p.x), to_double(p.y)); }

// ---------------------------------------------------------------- polynomials over Q
// Power basis, coefficient k of t^k; trimmed (no leading zeros).
using P1 = std::vector<Q>;
void trim(P1& p) {
  while (!p.empty() && ::sgn(p.back()) == 0) p.pop_back();
}
P1 bernstein_to_power(const std::vector<Q>& b) {
  const int n = int(b.size()) - 1;
  P1 a(n + 1);
  // a_k = C(n,k) * sum_i (-1)^(k-i) C(k,i) b_i
  for (int k = 0; k <= n; ++k) {
    Q acc = 0;
    mpz_class ck = 1;  // C(k, i)
    for (int i = 0; i <= k; ++i) {
      if (i > 0) ck = ck * (k - i + 1) / i;
      if ((k - i) % 2) acc -= Q(ck) * b[i];
      else acc += Q(ck) * b[i];
    }
    mpz_class cnk;
    mpz_bin_uiui(cnk.get_mpz_t(), n, k);
    a[k] = acc * Q(cnk);
  }
  trim(a);
  return a;
}
P1 mul(const P1& a, const P1& b) {
  if (a.empty() || b.empty()) return {};
  P1 r(a.size() + b.size() - 1, Q(0));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  trim(r);
  return r;
}
P1 sub(P1 a, const P1& b) {
  if (a.size() < b.size()) a.resize(b.size(), Q(0));
  for (std::size_t i = 0; i < b.size(); ++i) a[i] -= b[i];
  trim(a);
  return a;
}
P1 deriv(const P1& a) {
  P1 d;
  for (std::size_t k = 1; k < a.size(); ++k) d.push_back(a[k] * Q(long(k)));
  trim(d);
  return d;
}
/// Remainder and quotient of a / b (b nonzero).
P1 divmod(P1 a, const P1& b, P1* quot = nullptr) {
  P1 q(a.size() >= b.size() ? a.size() - b.size() + 1 : 0, Q(0));
  while (!a.empty() && a.size() >= b.size()) {
    const Q f = a.back() / b.back();
    const std::size_t sh = a.size() - b.size();
    q[sh] = f;
    for (std::size_t i = 0; i < b.size(); ++i) a[sh + i] -= f * b[i];
    a.pop_back();  // leading term cancels exactly
    trim(a);
  }
  if (quot) *quot = q;
  return a;
}
P1 gcd(P1 a, P1 b) {
  while (!b.empty()) {
    P1 r = divmod(a, b);
    a = std::move(b);
    b = std::move(r);
  }
  if (!a.empty()) {
    const Q lc = a.back();
    for (auto& c : a) c /= lc;
  }
  return a;
}
Q eval(const P1& a, const Q& t) {
  Q r = 0;
  for (std::size_t k = a.size(); k-- > 0;) r = r * t + a[k];
  return r;
}
/// Number of distinct roots in (lo, hi] of square-free f by Sturm's theorem.
int sturm_count(const P1& f, const Q& lo, const Q& hi) {
  std::vector<P1> seq{f, deriv(f)};
  while (!seq.back().empty()) {
    P1 r = divmod(seq[seq.size() - 2], seq.back());
    for (auto& c : r) c = -c;
    if (r.empty()) break;
    seq.push_back(std::move(r));
  }
  auto changes = [&](const Q& t) {
    int n = 0, last = 0;
    for (const auto& p : seq) {
      if (p.empty()) continue;
      const int v = ::sgn(eval(p, t));
      if (v == 0) continue;
      if (last != 0 && v != last) ++n;
      last = v;
    }
    return n;
  };
  return changes(lo) - changes(hi);
}

// ---------------------------------------------------------------- (a) regularity
/// Bernstein coefficients (degree m) of the derivative numerator N(t) of the
/// restricted curve: the control vectors for a polynomial curve; for a
/// rational one N = P'w - Pw' (degree 2n-2, in power basis then converted).
struct Hodograph {
  std::vector<V<Q>> bern;  // Bernstein coefficients
  P1 px, py;               // power basis
};
Hodograph hodograph(const CurveData& c) {
  Hodograph h;
  if (!c.rational) {
    h.bern = control_vectors(c.e);
  } else {
    std::vector<Q> bx, by, bw;
    for (std::size_t i = 0; i < c.hxy.size(); ++i) {
      bx.push_back(c.hxy[i].x);
      by.push_back(c.hxy[i].y);
      bw.push_back(c.hw[i].x);
    }
    const P1 X = bernstein_to_power(bx), Y = bernstein_to_power(by), W = bernstein_to_power(bw);
    h.px = sub(mul(deriv(X), W), mul(X, deriv(W)));
    h.py = sub(mul(deriv(Y), W), mul(Y, deriv(W)));
    // Power -> Bernstein of degree m: b_i = sum_{k<=i} C(i,k)/C(m,k) a_k.
    const int m = std::max(1, int(2 * (c.hxy.size() - 1)) - 2);
    for (int i = 0; i <= m; ++i) {
      V<Q> b{Q(0), Q(0)};
      for (int k = 0; k <= i; ++k) {
        mpz_class cik, cmk;
        mpz_bin_uiui(cik.get_mpz_t(), i, k);
        mpz_bin_uiui(cmk.get_mpz_t(), m, k);
        const Q f = Q(cik) / Q(cmk);
        if (k < int(h.px.size())) b.x += f * h.px[k];
        if (k < int(h.py.size())) b.y += f * h.py[k];
      }
      h.bern.push_back(b);
    }
  }
  return h;
}

/// Exact decision: does N (x, y) have a common zero in [0,1]? On yes, *where
/// gets a description of the (restricted-parameter) location t.
bool has_common_zero(const Hodograph& h0, std::optional<Q>* exact_t, double* approx_t) {
  Hodograph h = h0;
  if (h.px.empty() && h.py.empty() && !h.bern.empty()) {
    std::vector<Q> bx, by;
    for (const auto& b : h.bern) {
      bx.push_back(b.x);
      by.push_back(b.y);
    }
    h.px = bernstein_to_power(bx);
    h.py = bernstein_to_power(by);
  }
  P1 g = gcd(h.px, h.py);  // monic, or empty when both vanish identically
  if (g.empty()) {
    *exact_t = Q(0);
    return true;
  }
  if (g.size() == 1) return false;  // nonzero constant
  for (const Q& t : {Q(0), Q(1)})
    if (::sgn(eval(g, t)) == 0) {
      *exact_t = t;
      return true;
    }
  // Square-free part: roots are simple, so Sturm counts them and a sign change locates them.
  const P1 d = gcd(g, deriv(g));
  P1 f;
  divmod(g, d, &f);
  trim(f);
  if (sturm_count(f, Q(0), Q(1)) == 0) return false;
  if (f.size() == 2) {  // linear: the exact rational root
    *exact_t = Q(-f[0] / f[1]);
    return true;
  }
  Q lo = 0, hi = 1;
  for (int it = 0; it < 64; ++it) {
    const Q mid = (lo + hi) / 2;
    if (::sgn(eval(f, mid)) == 0) {
      *exact_t = mid;
      return true;
    }
    if (sturm_count(f, lo, mid) > 0) hi = mid;
    else lo = mid;
  }
  *approx_t = to_double(Q((lo + hi) / 2));
  return true;
}

/// The exact restricted curve data of an input curve (as check_input_assumptions builds it).
CurveData curve_data(const InputCurve& in) {
  CurveData c;
  c.rational = !in.is_polynomial();
  const bool full = in.t_start == 0 && in.t_end == 1;
  if (!c.rational) {
    c.e = full ? Poly<Q>(in.poles) : restrict_to(Poly<Q>(in.poles), in.t_start, in.t_end);
  } else {
    Poly<Q> xy, w;
    for (std::size_t k = 0; k < in.poles.size(); ++k) {
      xy.push_back(in.weights[k] * in.poles[k]);
      w.push_back({in.weights[k], Q(0)});
    }
    c.hxy = full ? xy : restrict_to(xy, in.t_start, in.t_end);
    c.hw = full ? w : restrict_to(w, in.t_start, in.t_end);
    // Unrestricted, the Euclidean points are the poles ((w p) / w, without
    // the divisions: a third of this function on rational input).
    c.e = full ? Poly<Q>(in.poles) : euclid(c.hxy, c.hw);
  }
  return c;
}

/// Interval certificate: every bisected piece of N has its Bernstein
/// coefficients in an open half-plane (so 0 is outside their hull). Returns
/// yes / unknown (never no: that needs the exact decision).
bool regular_certificate(Ctx& cx, Poly<I> start) {
  std::vector<std::pair<Poly<I>, int>> stack;
  stack.push_back({std::move(start), 0});
  while (!stack.empty()) {
    auto [c, d] = std::move(stack.back());
    stack.pop_back();
    V<I> lo, hi;
    ++cx.st.filter_calls;
    if (sector_of(c, false, &lo, &hi) == Tri::yes) continue;
    if (d >= cx.opt.regularity_certificate_depth) return false;
    auto [l, r] = bisect(c);
    stack.push_back({std::move(r), d + 1});
    stack.push_back({std::move(l), d + 1});
  }
  return true;
}
bool regular_certificate(Ctx& cx, const std::vector<V<Q>>& bern) { return regular_certificate(cx, to_i(bern)); }

V<Q> point_at(const CurveData& c, const Q& t) {
  if (!c.rational) return evaluate(c.e, t);
  const V<Q> xy = evaluate(c.hxy, t), w = evaluate(c.hw, t);
  return {Q(xy.x / w.x), Q(xy.y / w.x)};
}

/// A rational curve's N = X'W - XW' in intervals, straight from the
/// homogeneous control points (degree 2n - 1, one above N's true degree: its
/// leading terms cancel, and the elevated coefficients describe the same
/// polynomial, which is all regular_certificate() needs). With
/// X' = n sum_i (X_{i+1} - X_i) B_i^{n-1} and
/// B_i^{n-1} B_j^n = C(n-1,i) C(n,j) / C(2n-1,i+j) B_{i+j}^{2n-1}:
///   N_k = n sum_{i+j=k} C(n-1,i) C(n,j) / C(2n-1,k) ((X_{i+1}-X_i) W_j - X_j (W_{i+1}-W_i)).
/// No GMP operation: the exact power-basis hodograph() is built only when
/// the certificate fails (it was 15 % of rbg/float on rational C).
Poly<I> rational_hodograph_intervals(const CurveData& c) {
  const int n = int(c.hxy.size()) - 1;
  const Poly<I> X = to_i(c.hxy);
  std::vector<I> W(std::size_t(n) + 1);
  for (int i = 0; i <= n; ++i) W[std::size_t(i)] = to_i(c.hw[std::size_t(i)].x);
  const int m = 2 * n - 1;
  auto binom = [](int a, int b) {  // exact in a double for the degrees bguard accepts
    double r = 1;
    for (int k = 1; k <= b; ++k) r = r * (a - b + k) / k;
    return I(r);
  };
  Poly<I> N(std::size_t(m) + 1, V<I>{I(0), I(0)});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= n; ++j) {
      const I f = I(n) * binom(n - 1, i) * binom(n, j) / binom(m, i + j);
      const V<I> dX = X[std::size_t(i) + 1] - X[std::size_t(i)];
      const I dW = W[std::size_t(i) + 1] - W[std::size_t(i)];
      const V<I>& Xj = X[std::size_t(j)];
      N[std::size_t(i + j)] = N[std::size_t(i + j)] + f * (W[std::size_t(j)] * dX - dW * Xj);
    }
  return N;
}

void check_regular(Ctx& cx, int i) {
  CurveData& c = cx.cd[i];
  if (c.rational && !c.hxy.empty() && regular_certificate(cx, rational_hodograph_intervals(c))) return;
  const Hodograph h = hodograph(c);
  if (regular_certificate(cx, h.bern)) return;
  ++cx.st.exact_fallbacks;
  std::optional<Q> et;
  double at = 0;
  if (!has_common_zero(h, &et, &at)) return;
  c.irregular = true;
  if (cx.full()) return;
  const InputCurve& in = cx.set.curves[i];
  Violation v;
  v.kind = ViolationKind::irregular;
  v.curve_a = i;
  // Report the parameter of the input curve's own parametrisation.
  if (et) {
    const Q t = in.t_start + *et * (in.t_end - in.t_start);
    const V<Q> p = point_at(c, *et);
    v.where = "at t = " + rational_to_string(t) + " (x = " + num(to_double(p.x)) + ", y = " + num(to_double(p.y)) + ")";
  } else {
    const double t = to_double(in.t_start) + at * (to_double(in.t_end) - to_double(in.t_start));
    const V<Q> p = point_at(c, rational_from_double(at));  // display only
    v.where = "near t = " + num(t) + " (x = " + num(to_double(p.x)) + ", y = " + num(to_double(p.y)) + ")";
  }
  v.message = curve_name(cx.set, i) + " is irregular: its derivative vanishes " + v.where +
              " (BG Sec. 3.1 (a))";
  cx.out.push_back(std::move(v));
}

// ---------------------------------------------------------------- (b) corners
/// Outgoing tangent direction at end `e` (0: t=0, 1: t=1) of the restricted
/// curve: p_k - p_0 (resp. p_{n-k} - p_n) for the first pole k != the end.
/// Positive weights do not change the direction. Zero when all poles coincide.
V<Q> outgoing(const CurveData& c, int e) {
  const std::size_t n = c.e.size() - 1;
  const V<Q>& p = e == 0 ? c.e[0] : c.e[n];
  for (std::size_t k = 1; k <= n; ++k) {
    const V<Q>& q = e == 0 ? c.e[k] : c.e[n - k];
    if (q != p) return q - p;
  }
  return {Q(0), Q(0)};
}

std::uint64_t end_key(long curve, int end) { return std::uint64_t(curve) * 2 + std::uint64_t(end); }
std::uint64_t pair_key(std::uint64_t a, std::uint64_t b) {
  if (a > b) std::swap(a, b);
  return a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
}

// ---------------------------------------------------------------- (c) pair tests
struct PairItem {
  Piece a, b;
  int depth;
};

enum class PairResult { separated, crossing, undecided };

/// Ranges of n . p over a point set.
template <class FT>
void range(const Poly<FT>& pts, const V<FT>& n, FT* lo, FT* hi) {
  *lo = *hi = dot(n, pts[0]);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const FT v = dot(n, pts[i]);
    if constexpr (std::is_same_v<FT, Q>) {
      if (v < *lo) *lo = v;
      if (v > *hi) *hi = v;
    } else {
      *lo = I(std::min(lo->inf(), v.inf()), std::min(lo->sup(), v.sup()));
      *hi = I(std::max(hi->inf(), v.inf()), std::max(hi->sup(), v.sup()));
    }
  }
}
/// a < b certainly (yes), certainly not (no), or unknown.
Tri less(const Q& a, const Q& b) { return a < b ? Tri::yes : Tri::no; }
Tri less(const I& a, const I& b) {
  if (a.sup() < b.inf()) return Tri::yes;
  if (a.inf() >= b.sup()) return Tri::no;
  return Tri::unknown;
}
Tri tri_or(Tri a, Tri b) {
  if (a == Tri::yes || b == Tri::yes) return Tri::yes;
  if (a == Tri::unknown || b == Tri::unknown) return Tri::unknown;
  return Tri::no;
}
Tri tri_and(Tri a, Tri b) {
  if (a == Tri::no || b == Tri::no) return Tri::no;
  if (a == Tri::unknown || b == Tri::unknown) return Tri::unknown;
  return Tri::yes;
}

/// A fixed direction perpendicular (approximately, any direction is valid) to
/// the chord of `pts`: exact for Q, the double midpoint for intervals.
/// kExactNormal (intervals only): the interval enclosure of the exact normal
/// perp(back - front) instead, so that every certain comparison of the
/// interval test is the exact test's own (the local-frame filter below).
template <bool kExactNormal = false>
V<Q> chord_normal(const Poly<Q>& pts) { return perp(pts.back() - pts.front()); }
template <bool kExactNormal = false>
V<I> chord_normal(const Poly<I>& pts) {
  const V<I> c = pts.back() - pts.front();
  if constexpr (kExactNormal) return perp(c);
  else return {I(-c.y.inf() / 2 - c.y.sup() / 2), I(c.x.inf() / 2 + c.x.sup() / 2)};
}
template <class FT> bool is_zero_vec(const V<FT>& v) { return s(v.x) == 0 && s(v.y) == 0; }

/// One pair test in number type FT. `shared`: index pair of the single
/// permitted shared point (end of a, end of b), or none.
/// *split_hint: 0 a, 1 b, -1 the larger one.
template <class FT, bool kExactNormal = false>
Tri pair_test(const Poly<FT>& A, const Poly<FT>& B, int shared_a, int shared_b, bool* crossing, int* split_hint) {
  *crossing = false;
  *split_hint = -1;
  Tri acc = Tri::no;
  // Separating directions: the axes and both chord normals (the chords become
  // good separators as the pieces flatten under subdivision, Lemma 3.7).
  std::vector<V<FT>> dirs{{FT(1), FT(0)}, {FT(0), FT(1)}};
  V<FT> na = chord_normal<kExactNormal>(A), nb = chord_normal<kExactNormal>(B);
  if (!is_zero_vec(na)) dirs.push_back(na);
  if (!is_zero_vec(nb)) dirs.push_back(nb);
  if (shared_a < 0) {
    for (const auto& n : dirs) {
      FT la, ha, lb, hb;
      range(A, n, &la, &ha);
      range(B, n, &lb, &hb);
      acc = tri_or(acc, tri_or(less(ha, lb), less(hb, la)));
      if (acc == Tri::yes) return acc;
    }
  } else {
    // Cone test at the shared point v (hull(A) cap hull(B) = {v}).
    const V<FT> v = shared_a == 0 ? A.front() : A.back();
    std::vector<V<FT>> va, vb;
    // The shared end itself is left out by index: in interval arithmetic
    // v - v is only [-e, e] when v is not a double.
    const std::size_t ia = shared_a == 0 ? 0 : A.size() - 1, ib = shared_b == 0 ? 0 : B.size() - 1;
    for (std::size_t i = 0; i < A.size(); ++i)
      if (i != ia) va.push_back(A[i] - v);
    for (std::size_t i = 0; i < B.size(); ++i)
      if (i != ib) vb.push_back(B[i] - v);
    V<FT> la, ha, lb, hb;
    const Tri sa = sector_of(va, true, &la, &ha);
    const Tri sb = sector_of(vb, true, &lb, &hb);
    if (sa == Tri::yes && sb == Tri::yes) {
      acc = sectors_disjoint(la, ha, lb, hb);
      if (acc == Tri::yes) return acc;
    } else {
      acc = (sa == Tri::unknown || sb == Tri::unknown) ? Tri::unknown : Tri::no;
      if (sa == Tri::no) *split_hint = 0;
      else if (sb == Tri::no) *split_hint = 1;
    }
    // No line separates two sets sharing v; the parts of A and B away from v
    // are separated by the generic test after subdivision.
  }
  // Crossing certificate: A lies in its strip S_A (normal na), B in S_B; if
  // A's ends are strictly outside S_B on opposite sides and B's ends strictly
  // outside S_A on opposite sides, the parallelogram S_A cap S_B is crossed by
  // A between one pair of opposite sides and by B between the other: they meet.
  if (!is_zero_vec(na) && !is_zero_vec(nb)) {
    FT la, ha, lb, hb;
    range(A, na, &la, &ha);
    range(B, nb, &lb, &hb);
    const FT b0 = dot(na, B.front()), b1 = dot(na, B.back());
    const FT a0 = dot(nb, A.front()), a1 = dot(nb, A.back());
    const Tri bx = tri_or(tri_and(less(b0, la), less(ha, b1)), tri_and(less(b1, la), less(ha, b0)));
    const Tri ax = tri_or(tri_and(less(a0, lb), less(hb, a1)), tri_and(less(a1, lb), less(hb, a0)));
    const Tri cr = tri_and(ax, bx);
    if (cr == Tri::yes) {
      *crossing = true;
      return Tri::yes;
    }
    if (cr == Tri::unknown) acc = Tri::unknown;
  }
  return acc;
}

/// At a zero-angle corner (reported under (b)) the pieces touching it are
/// refined this many levels, then the rest near the corner is not tested.
constexpr int kZeroAngleDepth = 40;

struct PairChecker {
  Ctx& cx;
  double tiny;  // generic give-up size
  std::unordered_set<std::uint64_t> zero_angle;  // pair_key(end_key, end_key) reported under (b)
  std::unordered_set<std::uint64_t> reported;    // curve pairs already reported

  /// Permitted shared points of a and b: same tag on both (a vertex id both
  /// curves end at, or a split point of adjacent pieces of one curve).
  int shared(const Piece& a, const Piece& b, int* ea, int* eb) const {
    int n = 0;
    const long ta[2] = {a.tag0, a.tag1}, tb[2] = {b.tag0, b.tag1};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        if (ta[i] >= 0 && ta[i] == tb[j]) {
          ++n;
          *ea = i;
          *eb = j;
        }
    return n;
  }

  void report(const Piece& a, const Piece& b, bool certified, const std::string& extra) {
    const double x = (std::max(a.box[0], b.box[0]) + std::min(a.box[2], b.box[2])) / 2;
    const double y = (std::max(a.box[1], b.box[1]) + std::min(a.box[3], b.box[3])) / 2;
    emit(a.curve, b.curve, certified, "near " + point_str(x, y), extra);
  }

  /// The violation of curves ca, cb found at `where` (from report(), or from
  /// an InputCheckCache entry at the same piece pair: the same violation).
  void emit(int ca, int cb, bool certified, const std::string& where, const std::string& extra) {
    not_clean.insert(exact_pair(ca, cb));
    const std::uint64_t k = pair_key(std::uint64_t(ca), std::uint64_t(cb));
    if (!reported.insert(k).second || cx.full()) return;
    Violation v;
    v.kind = ViolationKind::intersection;
    v.curve_a = std::min(ca, cb);
    v.curve_b = std::max(ca, cb);
    v.certified = certified;
    v.where = where;
    // An exhausted budget is not a proof of an intersection: say so.
    if (!certified)
      v.message = v.curve_a == v.curve_b
                      ? curve_name(cx.set, v.curve_a) + " could not be certified free of self-intersections " + v.where
                      : curve_name(cx.set, v.curve_a) + " and " + curve_name(cx.set, v.curve_b) +
                            " could not be certified disjoint " + v.where;
    else if (v.curve_a == v.curve_b)
      v.message = curve_name(cx.set, v.curve_a) + " intersects itself " + v.where;
    else
      v.message = curve_name(cx.set, v.curve_a) + " and " + curve_name(cx.set, v.curve_b) + " intersect " + v.where;
    v.message += extra + " (BG Sec. 3.1 (c))";
    if (!certified) v.message += "; bguard mesh --no-input-check skips the check, at the user's risk";
    cx.out.push_back(std::move(v));
    emitted = Emitted{true, certified, where, extra};
  }
  /// The last violation pushed by emit() (for the InputCheckCache).
  struct Emitted {
    bool any = false, certified = true;
    std::string where, extra;
  } emitted;

  void check(Piece a0, Piece b0) {
    if (reported.count(pair_key(std::uint64_t(a0.curve), std::uint64_t(b0.curve)))) {
      not_clean.insert(exact_pair(a0.curve, b0.curve));
      return;
    }
    std::vector<PairItem> stack;
    stack.push_back({std::move(a0), std::move(b0), 0});
    std::size_t tests = 0;
    while (!stack.empty()) {
      PairItem it = std::move(stack.back());
      stack.pop_back();
      Piece& a = it.a;
      Piece& b = it.b;
      ++cx.st.pair_tests;
      if (++tests > cx.opt.max_pair_tests_per_pair) {
        report(a, b, false, " (could not certify separation: more than " +
                                std::to_string(cx.opt.max_pair_tests_per_pair) + " piece pairs)");
        return;
      }
      // Boxes are outward-rounded enclosures of the control points: disjoint boxes, disjoint hulls.
      if (a.box[2] < b.box[0] || b.box[2] < a.box[0] || a.box[3] < b.box[1] || b.box[3] < a.box[1]) continue;
      int ea = -1, eb = -1;
      const int ns = shared(a, b, &ea, &eb);
      if (ns == 1) {
        // A vertex (curve endpoint) shared by both: skip when (b) already
        // reported a zero-angle corner there (separation is not certifiable).
        const long tag = ea == 0 ? a.tag0 : a.tag1;
        if (tag < vertex_count) {
          const int enda = ea == 0 ? (a.lo == 0 ? 0 : -1) : (a.hi == 1 ? 1 : -1);
          const int endb = eb == 0 ? (b.lo == 0 ? 0 : -1) : (b.hi == 1 ? 1 : -1);
          // Drop only the part within zero_angle_depth levels of the corner:
          // the rest of the two pieces is still checked after subdivision.
          if (enda >= 0 && endb >= 0 && it.depth >= kZeroAngleDepth &&
              zero_angle.count(pair_key(end_key(a.curve, enda), end_key(b.curve, endb))))
            continue;
        }
      }
      const int sa = ns == 1 ? ea : -1, sb = ns == 1 ? eb : -1;
      bool crossing = false;
      int hint = -1;
      ++cx.st.filter_calls;
      Tri r = pair_test(a.e, b.e, sa, sb, &crossing, &hint);
      if (r == Tri::unknown) {
        make_exact(cx, a);
        make_exact(cx, b);
      }
      if (r == Tri::unknown && sa < 0 && (shares_end_point(*a.ex, *b.ex) || nested_hulls(a, b))) {
        // Decided without evaluating, with the exact test's answer "no" (no
        // crossing; the generic test sets no hint):
        // - an end control point of one piece equals one of the other's:
        //   that point is in both ranges along every direction (no strict
        //   separation), and the end lies in the other's strip (no crossing
        //   certificate). Pieces touching at an untagged point (duplicated
        //   or overlapping paths, T-junctions) stay undecided down to the
        //   give-up size, ~2 x 200 levels of mpq tests on ~600-bit numbers;
        // - one piece's control hull lies in the other's (nested_hulls): no
        //   direction separates nested ranges, and the inner piece's ends
        //   are inside the outer's strip.
        // Counted as the local-frame filter call and the exact fallback it
        // replaces (what these pairs took before).
        cx.st.filter_calls += 1;
        ++cx.st.exact_fallbacks;
        r = Tri::no;
        crossing = false;
        hint = -1;
      } else if (r == Tri::unknown) {
        // Second filter: the same test in the frame of a (pair_test is
        // invariant under translation: ranges along a direction, cones and
        // strips are all differences). B's local points are moved by the
        // interval difference of the two origins (the pieces overlap, so it
        // is small). Exact chord normals (as intervals): a certain answer is
        // then the exact test's own answer, crossing and hint included, so
        // the subdivision -- and every reported violation -- is unchanged.
        const Piece::LocalFrame &fa = local_frame(a), &fb = local_frame(b);
        const V<I> shift{I(fb.ox) - I(fa.ox), I(fb.oy) - I(fa.oy)};
        Poly<I> lb = fb.pts;
        for (auto& q : lb) q = q + shift;
        ++cx.st.filter_calls;
        r = pair_test<I, true>(fa.pts, lb, sa, sb, &crossing, &hint);
        if (r == Tri::unknown) {
          ++cx.st.exact_fallbacks;
          r = pair_test(*a.ex, *b.ex, sa, sb, &crossing, &hint);
        }
      }
      if (r == Tri::yes) {
        if (crossing) {
          report(a, b, true, "");
          return;
        }
        continue;
      }
      // Undecided: subdivide (budgets first).
      if (ns >= 1) {
        if (it.depth >= cx.opt.shared_endpoint_depth) {
          report(a, b, false, " (could not certify separation at their shared point within " +
                                  std::to_string(cx.opt.shared_endpoint_depth) + " subdivision levels)");
          return;
        }
      } else if (a.extent() < tiny && b.extent() < tiny) {
        report(a, b, false, " (could not certify separation: pieces smaller than 2^-" +
                                std::to_string(cx.opt.generic_size_exponent) + " of the instance size)");
        return;
      }
      const bool split_a = hint == 0 || (hint == -1 && a.extent() >= b.extent());
      Piece& p = split_a ? a : b;
      auto [l, rr] = split(cx, p);
      if (split_a) {
        stack.push_back({std::move(rr), b, it.depth + 1});
        stack.push_back({std::move(l), std::move(b), it.depth + 1});
      } else {
        stack.push_back({a, std::move(rr), it.depth + 1});
        stack.push_back({std::move(a), std::move(l), it.depth + 1});
      }
    }
  }
  /// Does an end control point of A equal an end control point of B (exactly)?
  static bool shares_end_point(const Poly<Q>& A, const Poly<Q>& B) {
    return A.front() == B.front() || A.front() == B.back() || A.back() == B.front() || A.back() == B.back();
  }
  /// Is one piece's control hull inside the other's? True when the two
  /// curves have the same exact restricted geometry (poles, and weights when
  /// rational), possibly reversed, and one piece's parameter interval lies in
  /// the other's (mapped by t -> 1 - t when reversed): a sub-curve's
  /// de Casteljau control points are convex combinations of the curve's
  /// (positive weights for rational curves), so its hull is inside.
  bool nested_hulls(const Piece& a, const Piece& b) {
    const int g = relation(a.curve, b.curve);
    if (g == 0) return false;
    const Q alo = g == 1 ? a.lo : Q(1 - a.hi), ahi = g == 1 ? a.hi : Q(1 - a.lo);
    return (alo >= b.lo && ahi <= b.hi) || (b.lo >= alo && b.hi <= ahi);
  }
  /// 1: curves ca, cb have equal exact restricted poles (and weights), 2:
  /// equal after reversing one, 0: neither (memoised per curve pair).
  int relation(int ca, int cb) {
    const auto [it, fresh] = same_geometry.emplace(exact_pair(ca, cb), 0);
    if (!fresh) return it->second;
    const CurveData &x = cx.cd[ca], &y = cx.cd[cb];
    if (x.rational != y.rational || x.e.size() != y.e.size()) return 0;
    const std::size_t n = x.e.size();
    auto equal = [&](bool rev) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = rev ? n - 1 - i : i;
        if (x.e[i] != y.e[j]) return false;
        if (x.rational && x.hw[i].x != y.hw[j].x) return false;
      }
      return true;
    };
    it->second = equal(false) ? 1 : (equal(true) ? 2 : 0);
    return it->second;
  }
  std::unordered_map<std::uint64_t, int> same_geometry;

  long vertex_count = 0;
  /// Curve pairs (exact_pair) that reported, or were skipped as reported
  /// (pair_key is a hash): never recorded as clean in an InputCheckCache.
  std::unordered_set<std::uint64_t> not_clean;
  static std::uint64_t exact_pair(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }
};

}  // namespace

struct InputCheckCache::Impl {
  bool bound = false;
  int max_split_depth = 0, generic_size_exponent = 0, shared_endpoint_depth = 0;
  std::size_t max_pair_tests_per_pair = 0;
  std::unordered_map<std::string, std::uint32_t> ids;  ///< exact curve data -> id
  struct Key {
    std::uint32_t a, b;
    double tiny;
    bool operator==(const Key& o) const { return a == o.a && b == o.b && tiny == o.tiny; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return std::hash<std::uint64_t>()((std::uint64_t(k.a) << 32 | k.b) * 0x9E3779B97F4A7C15ull) ^
             std::hash<double>()(k.tiny);
    }
  };
  std::unordered_set<Key, KeyHash> clean;
  /// Curve pairs that reported a violation: at which pair of their initial
  /// pieces (relative to each curve's first piece), and what it said.
  struct Bad {
    std::size_t rel_a = 0, rel_b = 0;
    bool certified = true;
    std::string where, extra;
  };
  std::unordered_map<Key, Bad, KeyHash> bad;
  /// Curves proven regular (a) and split into guardable pieces: the pieces
  /// (tags and curve index are set again by each check).
  std::unordered_map<std::uint32_t, std::vector<Piece>> pieces_of;

  /// Binds to the budgets that change pair answers; other budgets clear it.
  void bind(const InputCheckOptions& o) {
    if (bound && o.max_split_depth == max_split_depth && o.generic_size_exponent == generic_size_exponent &&
        o.shared_endpoint_depth == shared_endpoint_depth && o.max_pair_tests_per_pair == max_pair_tests_per_pair)
      return;
    clean.clear();
    bad.clear();
    pieces_of.clear();
    bound = true;
    max_split_depth = o.max_split_depth;
    generic_size_exponent = o.generic_size_exponent;
    shared_endpoint_depth = o.shared_endpoint_depth;
    max_pair_tests_per_pair = o.max_pair_tests_per_pair;
  }
  /// The id of a curve's exact data (poles, weights, parameter range; not
  /// its id or role, which the check does not read).
  std::uint32_t id_of(const InputCurve& c) {
    std::string k;
    auto put = [&](const Q& q) {
      k += q.get_str(62);
      k += ' ';
    };
    put(c.t_start);
    put(c.t_end);
    k += '|';
    for (const auto& p : c.poles) {
      put(p.x);
      put(p.y);
    }
    k += '|';
    for (const auto& w : c.weights) put(w);
    return ids.emplace(std::move(k), std::uint32_t(ids.size())).first->second;
  }
};
InputCheckCache::InputCheckCache() : impl(std::make_unique<Impl>()) {}
InputCheckCache::~InputCheckCache() = default;

InputCheckResult check_input_assumptions(const CurveSet& set, const InputCheckOptions& opt) {
  InputCheckResult res;
  Ctx cx{set, opt, {}, {}, {}};
  {
    // One upward-rounding scope for all interval arithmetic (Interval_nt<false>).
    CGAL::Protect_FPU_rounding<true> guard(CGAL_FE_UPWARD);
    const long N = long(set.curves.size());
    cx.cd.resize(N);

    // Exact restricted curves.
    for (long i = 0; i < N; ++i) cx.cd[i] = curve_data(set.curves[i]);

    // InputCheckCache: the ids of the curves' exact data.
    InputCheckCache::Impl* cache = opt.cache ? opt.cache->impl.get() : nullptr;
    std::vector<std::uint32_t> cid;
    if (cache) {
      cache->bind(opt);
      cid.resize(std::size_t(N));
      for (long i = 0; i < N; ++i) cid[std::size_t(i)] = cache->id_of(set.curves[std::size_t(i)]);
    }

    // (a) regularity (a curve of the cache's was proven regular: the same proof).
    for (long i = 0; i < N; ++i)
      if (!cache || !cache->pieces_of.count(cid[std::size_t(i)])) check_regular(cx, int(i));

    // Vertices: exact endpoint coincidences, grouped by the nearest doubles
    // (equal rationals have equal doubles), then compared exactly.
    struct PairHash {
      std::size_t operator()(const std::pair<double, double>& p) const {
        return std::hash<double>()(p.first) * 31 + std::hash<double>()(p.second);
      }
    };
    std::unordered_map<std::pair<double, double>, std::vector<std::uint64_t>, PairHash> groups;
    groups.reserve(2 * N);
    auto endpoint = [&](std::uint64_t k) -> const V<Q>& {
      const CurveData& c = cx.cd[k / 2];
      return k % 2 ? c.e.back() : c.e.front();
    };
    long nv = 0;
    std::vector<std::vector<std::uint64_t>> vertices;  // ends per vertex
    for (long i = 0; i < N; ++i)
      for (int e = 0; e < 2; ++e) {
        const std::uint64_t k = end_key(i, e);
        const V<Q>& p = endpoint(k);
        auto& g = groups[{to_double(p.x), to_double(p.y)}];
        long vid = -1;
        for (std::uint64_t o : g)
          if (endpoint(o) == p) {
            vid = o % 2 ? cx.cd[o / 2].v1 : cx.cd[o / 2].v0;
            break;
          }
        if (vid < 0) {
          vid = nv++;
          vertices.emplace_back();
        }
        g.push_back(k);
        vertices[vid].push_back(k);
        (e ? cx.cd[i].v1 : cx.cd[i].v0) = vid;
      }

    // (b) zero-angle corners at every vertex, every pair of ends there.
    PairChecker pc{cx, 0.0, {}, {}};
    pc.vertex_count = nv;
    for (const auto& ends : vertices) {
      if (ends.size() < 2) continue;
      std::vector<V<Q>> dirs;
      for (std::uint64_t k : ends) dirs.push_back(outgoing(cx.cd[k / 2], int(k % 2)));
      for (std::size_t x = 0; x < ends.size(); ++x)
        for (std::size_t y = x + 1; y < ends.size(); ++y) {
          const V<Q>& da = dirs[x];
          const V<Q>& db = dirs[y];
          if (is_zero_vec(da) || is_zero_vec(db)) continue;  // a point curve: reported under (a)
          ++cx.st.filter_calls;
          const V<I> ia{to_i(da.x), to_i(da.y)}, ib{to_i(db.x), to_i(db.y)};
          int c = sgn(cross(ia, ib)), d = 0;
          if (c == 0) d = sgn(dot(ia, ib));
          if (c == kUnknown || d == kUnknown) {
            ++cx.st.exact_fallbacks;
            c = ::sgn(cross(da, db));
            d = c == 0 ? ::sgn(dot(da, db)) : 0;
          }
          if (c != 0 || d <= 0) continue;
          const long ca = long(ends[x] / 2), cb = long(ends[y] / 2);
          pc.zero_angle.insert(pair_key(ends[x], ends[y]));
          if (cx.full()) continue;
          Violation v;
          v.kind = ViolationKind::zero_angle_corner;
          v.curve_a = std::min(ca, cb);
          v.curve_b = std::max(ca, cb);
          v.where = "at shared endpoint " + point_str(endpoint(ends[x]));
          auto end_name = [](std::uint64_t k) { return k % 2 ? "end (t = 1)" : "start (t = 0)"; };
          if (ca == cb)
            v.message = curve_name(set, ca) + " is closed and forms an angle-zero corner " + v.where +
                        ": the tangents at its start and end coincide (BG Sec. 3.1 (b))";
          else
            v.message = curve_name(set, ca) + " (" + end_name(ends[x]) + ") and " + curve_name(set, cb) + " (" +
                        end_name(ends[y]) + ") form an angle-zero corner " + v.where +
                        ": their outgoing tangent directions coincide (BG Sec. 3.1 (b))";
          cx.out.push_back(std::move(v));
        }
    }

    // (c) split every regular curve into guardable pieces (Def. 3.1): each
    // is strictly monotone in its axis direction, hence free of self-intersections
    // (for rational pieces by the variation-diminishing property).
    std::vector<Piece> pieces;
    long next_tag = nv;
    double bb[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (long i = 0; i < N; ++i) {
      if (cx.cd[i].irregular) continue;
      if (cache) {
        // The guardable pieces depend on the curve alone; only the tags are
        // this set's: the vertex ids at the ends, fresh tags shared by
        // neighbouring pieces (the same equalities as a fresh split gives).
        const auto it = cache->pieces_of.find(cid[std::size_t(i)]);
        if (it != cache->pieces_of.end()) {
          const std::size_t first = pieces.size();
          for (const Piece& c : it->second) {
            pieces.push_back(c);
            Piece& p = pieces.back();
            p.curve = int(i);
            p.tag0 = pieces.size() - 1 == first ? cx.cd[i].v0 : pieces[pieces.size() - 2].tag1;
            p.tag1 = pieces.size() - first == it->second.size() ? cx.cd[i].v1 : next_tag++;
          }
          for (std::size_t k = first; k < pieces.size(); ++k) {
            bb[0] = std::min(bb[0], pieces[k].box[0]);
            bb[1] = std::min(bb[1], pieces[k].box[1]);
            bb[2] = std::max(bb[2], pieces[k].box[2]);
            bb[3] = std::max(bb[3], pieces[k].box[3]);
          }
          continue;
        }
      }
      std::vector<Piece> stack{root_piece(cx, int(i))};
      stack.back().tag0 = cx.cd[i].v0;
      stack.back().tag1 = cx.cd[i].v1;
      const std::size_t first = pieces.size();
      bool failed = false;
      while (!stack.empty()) {
        Piece p = std::move(stack.back());
        stack.pop_back();
        V<I> lo, hi;
        ++cx.st.filter_calls;
        Tri g = sector_of(control_vectors(p.e), false, &lo, &hi);
        if (g == Tri::unknown) {
          ++cx.st.exact_fallbacks;
          make_exact(cx, p);
          V<Q> l2, h2;
          g = sector_of(control_vectors(*p.ex), false, &l2, &h2);
        }
        if (g == Tri::yes) {
          pieces.push_back(std::move(p));
          continue;
        }
        if (p.depth >= opt.max_split_depth) {
          failed = true;
          break;
        }
        auto [l, r] = split(cx, p);
        l.tag1 = r.tag0 = next_tag++;  // adjacent pieces share their split point
        stack.push_back(std::move(r));
        stack.push_back(std::move(l));
      }
      if (failed) {
        pieces.resize(first);
        if (!cx.full()) {
          Violation v;
          v.kind = ViolationKind::irregular;
          v.curve_a = i;
          v.certified = false;
          v.where = "somewhere in t in [" + rational_to_string(set.curves[i].t_start) + ", " +
                    rational_to_string(set.curves[i].t_end) + "]";
          v.message = curve_name(set, i) + " could not be split into guardable pieces within " +
                      std::to_string(opt.max_split_depth) + " bisections (could not certify regularity)";
          cx.out.push_back(std::move(v));
        }
        continue;
      }
      for (std::size_t k = first; k < pieces.size(); ++k) {
        bb[0] = std::min(bb[0], pieces[k].box[0]);
        bb[1] = std::min(bb[1], pieces[k].box[1]);
        bb[2] = std::max(bb[2], pieces[k].box[2]);
        bb[3] = std::max(bb[3], pieces[k].box[3]);
      }
      if (cache)
        cache->pieces_of.emplace(cid[std::size_t(i)],
                                 std::vector<Piece>(pieces.begin() + std::ptrdiff_t(first), pieces.end()));
    }
    cx.st.pieces = pieces.size();
    pc.tiny = pieces.empty() ? 0.0 : std::ldexp(std::max(bb[2] - bb[0], bb[3] - bb[1]), -opt.generic_size_exponent);

    // Candidate pairs by a bulk-loaded rtree over the outward-rounded boxes.
    namespace bgi = boost::geometry::index;
    using BPoint = boost::geometry::model::point<double, 2, boost::geometry::cs::cartesian>;
    using BBox = boost::geometry::model::box<BPoint>;
    using Value = std::pair<BBox, std::size_t>;
    std::vector<Value> values;
    values.reserve(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k)
      values.push_back({BBox(BPoint(pieces[k].box[0], pieces[k].box[1]), BPoint(pieces[k].box[2], pieces[k].box[3])), k});
    bgi::rtree<Value, bgi::quadratic<16>> tree(values.begin(), values.end());
    std::vector<Value> hits;
    // InputCheckCache: the curve pairs tested now; each curve's first piece.
    std::unordered_set<std::uint64_t> tested;
    std::vector<std::size_t> first_piece(std::size_t(N), 0);
    for (std::size_t k = pieces.size(); k-- > 0;) first_piece[std::size_t(pieces[k].curve)] = k;
    const std::size_t first_only = opt.pairs_with_first;
    for (std::size_t k = 0; k < pieces.size() && !cx.full(); ++k) {
      hits.clear();
      tree.query(bgi::intersects(values[k].first), std::back_inserter(hits));
      std::sort(hits.begin(), hits.end(), [](const Value& x, const Value& y) { return x.second < y.second; });
      for (const Value& h : hits) {
        if (h.second <= k) continue;
        const int ca = pieces[k].curve, cb = pieces[h.second].curve;  // ca <= cb (pieces in curve order)
        if (first_only && std::size_t(ca) >= first_only) continue;
        ++cx.st.candidate_pairs;
        if (cache) {
          const InputCheckCache::Impl::Key key{cid[std::size_t(ca)], cid[std::size_t(cb)], pc.tiny};
          if (cache->clean.count(key)) {
            ++cx.st.cached_pairs;
            continue;
          }
          // A pair that reported before reports the same at the same piece
          // pair (its piece pairs are visited in the same relative order);
          // its other piece pairs report nothing.
          const auto bit = cache->bad.find(key);
          if (bit != cache->bad.end()) {
            ++cx.st.cached_pairs;
            const InputCheckCache::Impl::Bad& b = bit->second;
            if (k - first_piece[std::size_t(ca)] == b.rel_a && h.second - first_piece[std::size_t(cb)] == b.rel_b)
              pc.emit(ca, cb, b.certified, b.where, b.extra);
            else if (pc.reported.count(pair_key(std::uint64_t(ca), std::uint64_t(cb))))
              pc.not_clean.insert(PairChecker::exact_pair(ca, cb));
            if (cx.full()) break;
            continue;
          }
          tested.insert(PairChecker::exact_pair(ca, cb));
          pc.emitted.any = false;
        }
        pc.check(pieces[k], pieces[h.second]);
        if (cache && pc.emitted.any)
          cache->bad.emplace(InputCheckCache::Impl::Key{cid[std::size_t(ca)], cid[std::size_t(cb)], pc.tiny},
                             InputCheckCache::Impl::Bad{k - first_piece[std::size_t(ca)],
                                                        h.second - first_piece[std::size_t(cb)], pc.emitted.certified,
                                                        pc.emitted.where, pc.emitted.extra});
        if (cx.full()) break;
      }
    }
    // Every piece pair of a tested curve pair was tested (the loop ran to
    // its end): the pairs that reported nothing are clean.
    if (cache && !cx.full())
      for (const std::uint64_t t : tested)
        if (!pc.not_clean.count(t)) cache->clean.insert({cid[t >> 32], cid[t & 0xffffffffu], pc.tiny});
  }
  res.violations = std::move(cx.out);
  res.stats = cx.st;
  return res;
}

std::vector<SingularParameter> singular_parameters(const InputCurve& in, int bits) {
  const CurveData c = curve_data(in);
  Hodograph h = hodograph(c);
  if (h.px.empty() && h.py.empty()) {
    std::vector<Q> bx, by;
    for (const auto& b : h.bern) {
      bx.push_back(b.x);
      by.push_back(b.y);
    }
    h.px = bernstein_to_power(bx);
    h.py = bernstein_to_power(by);
  }
  std::vector<SingularParameter> out;
  const P1 g = gcd(h.px, h.py);
  if (g.empty()) return {{Q(0), Q(1), false}};  // N vanishes identically: a constant curve
  if (g.size() == 1) return out;
  const P1 d = gcd(g, deriv(g));
  P1 f;
  divmod(g, d, &f);
  trim(f);
  const Q width = Q(mpz_class(1), mpz_class(1) << bits);
  if (::sgn(eval(f, Q(0))) == 0) out.push_back({Q(0), Q(0), true});
  // Isolate the roots in (0, 1] (Sturm counts roots in (lo, hi]).
  std::vector<std::pair<Q, Q>> stack{{Q(0), Q(1)}};
  std::vector<SingularParameter> inner;
  while (!stack.empty()) {
    auto [lo, hi] = stack.back();
    stack.pop_back();
    const int n = sturm_count(f, lo, hi);
    if (n == 0) continue;
    if (n > 1) {  // (lo, mid] and (mid, hi]: a root at hi stays the right end of its interval
      const Q mid = (lo + hi) / 2;
      stack.push_back({mid, hi});
      stack.push_back({lo, mid});
      continue;
    }
    if (::sgn(eval(f, hi)) == 0) {
      inner.push_back({hi, hi, true});
      continue;
    }
    // One root in (lo, hi), hi not a root: refine.
    Q a = lo, b = hi;
    bool exact = false;
    while (b - a > width) {
      const Q m = (a + b) / 2;
      if (::sgn(eval(f, m)) == 0) {
        a = b = m;
        exact = true;
        break;
      }
      if (sturm_count(f, a, m) > 0) b = m;
      else a = m;
    }
    if (!exact) {
      const Q r = simplest_between(a, b);  // a rational root is found exactly when it is the simplest there
      if (::sgn(eval(f, r)) == 0) {
        a = b = r;
        exact = true;
      }
    }
    inner.push_back({a, b, exact});
  }
  std::sort(inner.begin(), inner.end(), [](const SingularParameter& x, const SingularParameter& y) { return x.lo < y.lo; });
  inner.erase(std::unique(inner.begin(), inner.end(),
                          [](const SingularParameter& x, const SingularParameter& y) { return x.exact && y.exact && x.lo == y.lo; }),
              inner.end());
  out.insert(out.end(), inner.begin(), inner.end());
  return out;
}

}  // namespace bguard
