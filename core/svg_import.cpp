#include "core/svg_import.hpp"

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>
#include <mpfr.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <set>
#include <string_view>
#include <unordered_map>

#include "core/errors.hpp"
#include "core/file_io.hpp"

namespace bguard {

namespace {

constexpr const char* kSvgNs = "http://www.w3.org/2000/svg";

// ---------------------------------------------------------------------------
// Exact affine maps: x' = a x + c y + e, y' = b x + d y + f (SVG's matrix()).
struct Affine {
  Rational a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
  Vec2<Rational> operator()(const Vec2<Rational>& p) const {
    return {Rational(a * p.x + c * p.y + e), Rational(b * p.x + d * p.y + f)};
  }
  /// (*this) o n: n applied first.
  Affine then_inner(const Affine& n) const {
    return {Rational(a * n.a + c * n.b), Rational(b * n.a + d * n.b), Rational(a * n.c + c * n.d),
            Rational(b * n.c + d * n.d), Rational(a * n.e + c * n.f + e), Rational(b * n.e + d * n.f + f)};
  }
};

Affine translation(const Rational& x, const Rational& y) { return {1, 0, 0, 1, x, y}; }

/// A parse failure at a position of an attribute value (converted to an
/// InputError naming the element).
struct SyntaxError {
  std::string what;
};

/// An element that is valid SVG but uses something bguard does not read: the
/// element is skipped with a warning (never read wrongly).
struct Unsupported {
  std::string what;
};

// ---------------------------------------------------------------------------
// Numbers: SVG's grammar, converted exactly (0.1 is 1/10). Mantissa and
// exponent are bounded so that a hostile "1e999999999" costs nothing.
struct Scanner {
  std::string_view s;
  std::size_t i = 0;

  void skip_ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r' || s[i] == '\f')) ++i;
  }
  void skip_ws_comma() {
    skip_ws();
    if (i < s.size() && s[i] == ',') {
      ++i;
      skip_ws();
    }
  }
  bool at_end() {
    skip_ws();
    return i >= s.size();
  }
  bool number_starts() {
    skip_ws();
    return i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == '-' || s[i] == '+');
  }
  [[noreturn]] void fail(const std::string& what) const {
    std::string near(s.substr(i, 20));
    throw SyntaxError{what + " at character " + std::to_string(i + 1) +
                      (i < s.size() ? " (near \"" + near + "\")" : " (at the end)")};
  }
  Rational number() {
    skip_ws();
    const std::size_t start = i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    std::size_t digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    if (i < s.size() && s[i] == '.') {
      ++i;
      while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    }
    if (digits == 0) {
      i = start;
      fail("expected a number");
    }
    if (digits > 1000) {
      i = start;
      fail("number with more than 1000 digits");
    }
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      // An exponent only when digits follow ("1em" is a number and a unit).
      std::size_t j = i + 1;
      if (j < s.size() && (s[j] == '-' || s[j] == '+')) ++j;
      if (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) {
        const std::size_t e0 = j;
        while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
        if (j - e0 > 4 || std::stol(std::string(s.substr(e0, j - e0))) > 1000) {
          i = start;
          fail("number exponent beyond +-1000");
        }
        i = j;
      }
    }
    auto q = parse_decimal(s.substr(start, i - start));
    if (!q) {
      i = start;
      fail("malformed number");
    }
    return *q;
  }
  bool flag() {
    skip_ws();
    if (i < s.size() && (s[i] == '0' || s[i] == '1')) return s[i++] == '1';
    fail("expected an arc flag 0 or 1");
  }
};

std::string trim(std::string_view v) {
  std::size_t a = 0, b = v.size();
  while (a < b && std::isspace(static_cast<unsigned char>(v[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(v[b - 1]))) --b;
  return std::string(v.substr(a, b - a));
}

/// A length with an absolute unit, in user units (CSS: 96 px per inch;
/// mm = 96/25.4 exactly). Relative units cannot be resolved without a
/// viewport and font: the element is skipped (reported).
Rational length(const std::string& text, const char* attr) {
  Scanner sc{text};
  Rational v = sc.number();
  std::string unit = trim(sc.s.substr(sc.i));
  if (unit.empty() || unit == "px") return v;
  if (unit == "pt") return v * Rational(4, 3);
  if (unit == "pc") return v * 16;
  if (unit == "in") return v * 96;
  if (unit == "cm") return v * Rational(4800, 127);
  if (unit == "mm") return v * Rational(480, 127);
  if (unit == "%" || unit == "em" || unit == "ex" || unit == "rem" || unit == "vw" || unit == "vh")
    throw Unsupported{std::string("relative length unit \"") + unit + "\" in " + attr + " (needs a viewport or font)"};
  throw SyntaxError{std::string("bad length \"") + text + "\" in " + attr};
}

// ---------------------------------------------------------------------------
// Angles. cos and sin of an angle in degrees are rational only at multiples of
// 90 degrees; any other rotation is replaced by the exact rotation through the
// rational point ((1 - t^2) / (1 + t^2), 2 t / (1 + t^2)) of the unit circle,
// t the simplest rational within 2^-55 of tan(angle / 2): still a rotation
// (c^2 + s^2 = 1 exactly), off by at most 2^-54 rad (|d atan| <= |dt|, times 2).

/// tan(x degrees), evaluated in MPFR at 256 bits (error far below 2^-200 for
/// the arguments used), as an exact rational.
Rational tan_degrees(const Rational& deg) {
  mpfr_t x, pi;
  mpfr_inits2(256, x, pi, (mpfr_ptr) nullptr);
  mpfr_set_q(x, deg.get_mpq_t(), MPFR_RNDN);
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_mul(x, x, pi, MPFR_RNDN);
  mpfr_div_ui(x, x, 180, MPFR_RNDN);
  mpfr_tan(x, x, MPFR_RNDN);
  mpq_t q;
  mpq_init(q);
  mpfr_get_q(q, x);
  Rational r(q);
  mpq_clear(q);
  mpfr_clears(x, pi, (mpfr_ptr) nullptr);
  return r;
}

/// deg reduced into [0, 360).
Rational reduce_degrees(const Rational& deg, int period) {
  const Rational turns = deg / period;
  mpz_class fl;
  mpz_fdiv_q(fl.get_mpz_t(), turns.get_num_mpz_t(), turns.get_den_mpz_t());
  return deg - Rational(fl) * period;
}

/// (cos, sin) of a rotation by `deg` degrees: exact at multiples of 90,
/// otherwise the rational rotation described above (*approximated = true).
std::pair<Rational, Rational> rotation(const Rational& deg, bool* approximated) {
  const Rational r = reduce_degrees(deg, 360);
  *approximated = false;
  if (r == 0) return {1, 0};
  if (r == 90) return {0, 1};
  if (r == 180) return {-1, 0};
  if (r == 270) return {0, -1};
  *approximated = true;
  const Rational half = r > 180 ? Rational((r - 360) / 2) : Rational(r / 2);  // in (-90, 90)
  const Rational t0 = tan_degrees(half);
  const Rational tol(1, mpz_class(1) << 55);
  const Rational t = simplest_between(t0 - tol, t0 + tol);
  const Rational den = 1 + t * t;
  return {Rational((1 - t * t) / den), Rational(2 * t / den)};
}

/// tan(deg) for skewX / skewY: exact at multiples of 45 degrees (mod 180: 0,
/// 45, 135), otherwise the simplest rational within 2^-55 max(1, |tan|).
Rational skew_tangent(const Rational& deg, bool* approximated) {
  const Rational r = reduce_degrees(deg, 180);
  *approximated = false;
  if (r == 0) return 0;
  if (r == 45) return 1;
  if (r == 135) return -1;
  if (r == 90) throw SyntaxError{"skew angle of 90 degrees (infinite tangent)"};
  *approximated = true;
  const Rational t0 = tan_degrees(r);
  const Rational tol = Rational(1, mpz_class(1) << 55) * std::max(Rational(1), Rational(abs(t0)));
  return simplest_between(t0 - tol, t0 + tol);
}

// ---------------------------------------------------------------------------
// Square roots for arc centres: exact when the rational is a square of a
// rational; otherwise the simplest rational in [lo, hi), an interval of width
// 2^-k <= 2^-53 max(1, sqrt(Q)) that contains sqrt(Q).
Rational sqrt_rational(const Rational& q, bool* approximated) {
  *approximated = false;
  if (q == 0) return 0;
  const mpz_class& n = q.get_num();
  const mpz_class& d = q.get_den();
  if (mpz_perfect_square_p(n.get_mpz_t()) && mpz_perfect_square_p(d.get_mpz_t())) {
    mpz_class sn, sd;
    mpz_sqrt(sn.get_mpz_t(), n.get_mpz_t());
    mpz_sqrt(sd.get_mpz_t(), d.get_mpz_t());
    Rational r(sn, sd);
    r.canonicalize();
    return r;
  }
  *approximated = true;
  // 2^e <= sqrt(q) for e = floor((bits(n) - bits(d) - 1) / 2) when positive.
  const long bn = long(mpz_sizeinbase(n.get_mpz_t(), 2)), bd = long(mpz_sizeinbase(d.get_mpz_t(), 2));
  const long e = std::max(0L, (bn - bd - 1) / 2);
  const long k = 53 - e;
  mpz_class scaled;
  if (k >= 0) {
    mpz_class num = n << (2 * k);
    mpz_fdiv_q(scaled.get_mpz_t(), num.get_mpz_t(), d.get_mpz_t());
  } else {
    mpz_class den = d << (-2 * k);
    mpz_fdiv_q(scaled.get_mpz_t(), n.get_mpz_t(), den.get_mpz_t());
  }
  mpz_class root;
  mpz_sqrt(root.get_mpz_t(), scaled.get_mpz_t());
  auto scale = [&](const mpz_class& v) {
    Rational r = k >= 0 ? Rational(v, mpz_class(1) << k) : Rational(v * (mpz_class(1) << -k));
    r.canonicalize();
    return r;
  };
  const Rational lo = scale(root), hi = scale(root + 1);
  // sqrt(q) lies in [lo, hi); the simplest rational strictly between is as
  // close (lo itself only when it is sqrt(q), excluded above).
  return simplest_between(lo, hi);
}

// ---------------------------------------------------------------------------
// Arcs (SVG 1.1 F.6.5 / SVG 2 "Elliptical arc implementation notes").
//
// In the unit frame u = D^-1 R^T (p - m) (m the chord's midpoint, R the
// x-axis-rotation, D = diag(rx, ry)) the ellipse is a circle of radius 1 (or
// of radius h = |v| when SVG scales too-small radii up) and the endpoints are
// +-v. A circular arc piece from P to Q (vectors from the centre, |P| = |Q| =
// r, angle delta < pi) is EXACTLY the rational quadratic
//     poles  C + P,  C + (P + Q) r^2 / (r^2 + P.Q),  C + Q,
//     weights 1, k, k  with k = (r^2 + P.Q) / (2 r^2) = cos^2(delta / 2):
// the middle pole is the tangents' intersection and w1^2 / (w0 w2) = k =
// cos^2(delta/2) is the standard form's w^2 (a Moebius reparametrisation
// takes (1, k, k) to (1, cos(delta/2), 1)). Every number is rational even
// when cos(delta/2) is not, so no weight is approximated. Pieces: one when the
// sweep is below pi, two (split at the rational quarter point C + J P) for a
// half circle, three (at -Q and -P) above pi: each sweep below pi.
//
// The centre is m + sigma J v with sigma = sqrt((1 - h^2) / h^2): irrational
// unless that is a square. Then sigma is replaced by a rational within 2^-53
// max(1, sigma) (sqrt_rational), the centre stays on the chord's bisector, so
// both endpoints lie exactly on the circle about the new centre (radius^2 =
// h^2 (1 + sigma^2), rational), and the written arc is an exact circular arc
// through the exact endpoints that lies within 2 h |dsigma| <= 2^-52 of the
// true unit circle; mapped by R D and the transforms, within 2^-52 times the
// drawn ellipse's larger semi-axis of the true ellipse (docs/formats.md).
struct ArcStats {
  std::size_t arcs = 0, centre_approximated = 0, rotation_approximated = 0;
};

void arc_to(std::vector<OutlineSegment>& out, const Vec2<Rational>& p1, const Vec2<Rational>& p2, Rational rx,
            Rational ry, const Rational& phi_deg, bool large, bool sweep, ArcStats& st) {
  if (p1 == p2) return;  // SVG: an arc between equal points is omitted
  rx = abs(rx);
  ry = abs(ry);
  if (rx == 0 || ry == 0) {  // SVG: a zero radius makes the arc a straight line
    out.push_back({{p1, p2}, {}});
    return;
  }
  ++st.arcs;
  bool rot_approx = false;
  const auto [c, s] = rotation(phi_deg, &rot_approx);
  if (rot_approx) ++st.rotation_approximated;
  const Vec2<Rational> m{Rational((p1.x + p2.x) / 2), Rational((p1.y + p2.y) / 2)};
  const Vec2<Rational> half{Rational((p1.x - p2.x) / 2), Rational((p1.y - p2.y) / 2)};
  const Vec2<Rational> v{Rational((c * half.x + s * half.y) / rx), Rational((-s * half.x + c * half.y) / ry)};
  const Rational h2 = v.x * v.x + v.y * v.y;
  Vec2<Rational> C{0, 0};
  if (h2 < 1) {
    bool approx = false;
    const Rational sigma = sqrt_rational(Rational((1 - h2) / h2), &approx);
    if (approx) ++st.centre_approximated;
    const Rational sg = large != sweep ? sigma : Rational(-sigma);
    C = {Rational(sg * v.y), Rational(-sg * v.x)};
  }  // else: the radii are scaled up to h (SVG), the centre is the midpoint
  const Vec2<Rational> A{Rational(v.x - C.x), Rational(v.y - C.y)}, B{Rational(-v.x - C.x), Rational(-v.y - C.y)};
  const Rational r2 = A.x * A.x + A.y * A.y;
  const int dir = sweep ? 1 : -1;  // positive angle direction (+x towards +y) for sweep = 1
  const int turn = dir * sgn(Rational(A.x * B.y - A.y * B.x));
  auto neg = [](const Vec2<Rational>& p) { return Vec2<Rational>{Rational(-p.x), Rational(-p.y)}; };
  std::vector<std::pair<Vec2<Rational>, Vec2<Rational>>> pieces;
  if (turn > 0) {
    pieces = {{A, B}};
  } else if (turn == 0) {  // a half circle: A = -B
    const Vec2<Rational> M = dir > 0 ? Vec2<Rational>{Rational(-A.y), A.x} : Vec2<Rational>{A.y, Rational(-A.x)};
    pieces = {{A, M}, {M, B}};
  } else {
    pieces = {{A, neg(B)}, {neg(B), neg(A)}, {neg(A), B}};
  }
  // u -> m + R D u, exact.
  auto to_local = [&](const Vec2<Rational>& u) {
    const Rational x = rx * u.x, y = ry * u.y;
    return Vec2<Rational>{Rational(m.x + c * x - s * y), Rational(m.y + s * x + c * y)};
  };
  const std::size_t first = out.size();
  for (const auto& [P, Q] : pieces) {
    const Rational pq = P.x * Q.x + P.y * Q.y;
    const Rational f = r2 / (r2 + pq);
    const Vec2<Rational> mid{Rational(C.x + (P.x + Q.x) * f), Rational(C.y + (P.y + Q.y) * f)};
    const Rational k = (r2 + pq) / (2 * r2);
    OutlineSegment seg;
    seg.poles = {to_local({Rational(C.x + P.x), Rational(C.y + P.y)}), to_local(mid),
                 to_local({Rational(C.x + Q.x), Rational(C.y + Q.y)})};
    seg.weights = {Rational(1), k, k};
    out.push_back(std::move(seg));
  }
  // The algebra makes the ends p1 and p2 exactly (R R^T = I); kept literal.
  out[first].poles.front() = p1;
  out.back().poles.back() = p2;
}

// ---------------------------------------------------------------------------
// Path data (SVG 1.1 8.3, SVG 2 9.3).
std::vector<Subpath> parse_path(std::string_view d, ArcStats& st) {
  std::vector<Subpath> out;
  Scanner sc{d};
  Vec2<Rational> cur{0, 0}, start{0, 0}, last_ctrl{0, 0};
  char prev = 0;
  bool open = false;  // a subpath is being drawn (out.back())
  auto begin = [&](const Vec2<Rational>& p) {
    out.push_back({});
    open = true;
    cur = start = p;
  };
  auto ensure_open = [&] {
    if (!open) begin(cur);  // a drawing command after Z starts at the subpath's start
  };
  auto pt = [&](bool rel) {
    Rational x = sc.number();
    sc.skip_ws_comma();
    Rational y = sc.number();
    sc.skip_ws_comma();
    return rel ? Vec2<Rational>{Rational(cur.x + x), Rational(cur.y + y)} : Vec2<Rational>{x, y};
  };
  auto segs = [&]() -> std::vector<OutlineSegment>& { return out.back().segments; };
  sc.skip_ws();
  if (sc.at_end()) return out;
  while (!sc.at_end()) {
    const char cmd = sc.s[sc.i];
    if (!std::isalpha(static_cast<unsigned char>(cmd))) sc.fail("expected a path command");
    ++sc.i;
    const bool rel = std::islower(static_cast<unsigned char>(cmd));
    const char C = char(std::toupper(static_cast<unsigned char>(cmd)));
    if (prev == 0 && C != 'M') {
      --sc.i;
      sc.fail("path data must begin with M or m");
    }
    if (std::string_view("MZLHVCSQTA").find(C) == std::string_view::npos) {
      --sc.i;
      sc.fail(std::string("unknown path command '") + cmd + "'");
    }
    if (C == 'Z') {
      if (open) {
        if (cur != start) segs().push_back({{cur, start}, {}});
        out.back().closed = true;
        open = false;
      }
      cur = start;
      prev = 'Z';
      sc.skip_ws_comma();
      continue;
    }
    bool first = true;
    do {
      switch (C) {
        case 'M': {
          const Vec2<Rational> p = pt(rel);
          if (first) begin(p);
          else {  // further pairs are implicit line-tos
            ensure_open();
            segs().push_back({{cur, p}, {}});
            cur = p;
          }
          break;
        }
        case 'L': {
          ensure_open();
          const Vec2<Rational> p = pt(rel);
          segs().push_back({{cur, p}, {}});
          cur = p;
          break;
        }
        case 'H':
        case 'V': {
          ensure_open();
          Rational v = sc.number();
          sc.skip_ws_comma();
          Vec2<Rational> p = cur;
          (C == 'H' ? p.x : p.y) = rel ? Rational((C == 'H' ? cur.x : cur.y) + v) : v;
          segs().push_back({{cur, p}, {}});
          cur = p;
          break;
        }
        case 'C':
        case 'S': {
          ensure_open();
          Vec2<Rational> c1;
          if (C == 'C') c1 = pt(rel);
          else {
            c1 = (prev == 'C' || prev == 'S') ? Vec2<Rational>{Rational(2 * cur.x - last_ctrl.x), Rational(2 * cur.y - last_ctrl.y)}
                                          : cur;
          }
          const Vec2<Rational> c2 = pt(rel), p = pt(rel);
          segs().push_back({{cur, c1, c2, p}, {}});
          last_ctrl = c2;
          cur = p;
          break;
        }
        case 'Q':
        case 'T': {
          ensure_open();
          Vec2<Rational> c1;
          if (C == 'Q') c1 = pt(rel);
          else {
            c1 = (prev == 'Q' || prev == 'T') ? Vec2<Rational>{Rational(2 * cur.x - last_ctrl.x), Rational(2 * cur.y - last_ctrl.y)}
                                          : cur;
          }
          const Vec2<Rational> p = pt(rel);
          segs().push_back({{cur, c1, p}, {}});
          last_ctrl = c1;
          cur = p;
          break;
        }
        case 'A': {
          ensure_open();
          Rational rx = sc.number();
          sc.skip_ws_comma();
          Rational ry = sc.number();
          sc.skip_ws_comma();
          Rational phi = sc.number();
          sc.skip_ws_comma();
          const bool large = sc.flag();
          sc.skip_ws_comma();
          const bool sweep = sc.flag();
          sc.skip_ws_comma();
          const Vec2<Rational> p = pt(rel);
          arc_to(segs(), cur, p, rx, ry, phi, large, sweep, st);
          cur = p;
          break;
        }
      }
      // Uppercase: S and T reflect only after C/S and Q/T; pairs after M are line-tos.
      prev = C == 'M' && !first ? 'L' : C;
      first = false;
      sc.skip_ws_comma();
    } while (sc.number_starts());
  }
  return out;
}

// ---------------------------------------------------------------------------
// Transforms (SVG 1.1 7.6).
Affine parse_transform(std::string_view text, ArcStats& st, ImportNotes& notes, const std::string& where) {
  Scanner sc{text};
  Affine m;
  while (!sc.at_end()) {
    std::size_t j = sc.i;
    while (j < sc.s.size() && std::isalpha(static_cast<unsigned char>(sc.s[j]))) ++j;
    const std::string name(sc.s.substr(sc.i, j - sc.i));
    sc.i = j;
    sc.skip_ws();
    if (sc.i >= sc.s.size() || sc.s[sc.i] != '(') sc.fail(name.empty() ? "expected a transform name" : "expected '('");
    ++sc.i;
    std::vector<Rational> a;
    while (sc.number_starts()) {
      a.push_back(sc.number());
      sc.skip_ws_comma();
    }
    sc.skip_ws();
    if (sc.i >= sc.s.size() || sc.s[sc.i] != ')') sc.fail("expected ')'");
    ++sc.i;
    sc.skip_ws_comma();
    auto want = [&](std::initializer_list<std::size_t> counts) {
      if (std::find(counts.begin(), counts.end(), a.size()) == counts.end())
        throw SyntaxError{name + "() with " + std::to_string(a.size()) + " arguments"};
    };
    Affine t;
    if (name == "matrix") {
      want({6});
      t = {a[0], a[1], a[2], a[3], a[4], a[5]};
    } else if (name == "translate") {
      want({1, 2});
      t = translation(a[0], a.size() > 1 ? a[1] : Rational(0));
    } else if (name == "scale") {
      want({1, 2});
      t = {a[0], 0, 0, a.size() > 1 ? a[1] : a[0], 0, 0};
    } else if (name == "rotate") {
      want({1, 3});
      bool approx = false;
      const auto [c, s] = rotation(a[0], &approx);
      if (approx) {
        notes.add("rotation by a non-right angle: exact rational rotation within 2^-54 rad (docs/formats.md)", where,
                  false);
      }
      t = {c, s, Rational(-s), c, 0, 0};
      if (a.size() == 3) t = translation(a[1], a[2]).then_inner(t).then_inner(translation(-a[1], -a[2]));
    } else if (name == "skewX" || name == "skewY") {
      want({1});
      bool approx = false;
      const Rational tn = skew_tangent(a[0], &approx);
      if (approx)
        notes.add("skew by a non-multiple of 45 degrees: tangent within 2^-55 max(1, |tan|) (docs/formats.md)", where,
                  false);
      t = name == "skewX" ? Affine{1, 0, tn, 1, 0, 0} : Affine{1, tn, 0, 1, 0, 0};
    } else {
      throw SyntaxError{"unknown transform \"" + name + "\""};
    }
    m = m.then_inner(t);
  }
  return m;
}

std::vector<Vec2<Rational>> parse_points(std::string_view text) {
  Scanner sc{text};
  std::vector<Vec2<Rational>> pts;
  while (!sc.at_end()) {
    Rational x = sc.number();
    sc.skip_ws_comma();
    if (sc.at_end()) throw SyntaxError{"odd number of coordinates in points"};
    Rational y = sc.number();
    sc.skip_ws_comma();
    pts.push_back({x, y});
  }
  return pts;
}

// ---------------------------------------------------------------------------
// Presentation: fill, fill-rule, stroke, visibility inherit; display does not.
struct Paint {
  bool fill = true;  // SVG's initial fill is black
  FillRule rule = FillRule::nonzero;
  bool stroke = false;
  bool hidden = false;
};

std::optional<std::string> attr(xmlNode* n, const char* name) {
  xmlChar* v = xmlGetNoNsProp(n, reinterpret_cast<const xmlChar*>(name));
  if (!v) return std::nullopt;
  std::string s(reinterpret_cast<const char*>(v));
  xmlFree(v);
  return s;
}

/// href or xlink:href.
std::optional<std::string> href(xmlNode* n) {
  if (auto h = attr(n, "href")) return h;
  xmlChar* v = xmlGetNsProp(n, reinterpret_cast<const xmlChar*>("href"),
                            reinterpret_cast<const xmlChar*>("http://www.w3.org/1999/xlink"));
  if (!v) return std::nullopt;
  std::string s(reinterpret_cast<const char*>(v));
  xmlFree(v);
  return s;
}

/// The element's presentation properties: attributes, overridden by the
/// style attribute's declarations (CSS from <style> sheets is not applied and
/// is reported once per file).
std::map<std::string, std::string> properties(xmlNode* n) {
  std::map<std::string, std::string> p;
  for (const char* k : {"fill", "fill-rule", "stroke", "display", "visibility", "clip-path", "mask", "filter",
                        "marker-start", "marker-mid", "marker-end", "marker"})
    if (auto v = attr(n, k)) p[k] = trim(*v);
  if (auto style = attr(n, "style")) {
    std::string_view s = *style;
    std::size_t pos = 0;
    while (pos <= s.size()) {
      std::size_t semi = s.find(';', pos);
      if (semi == std::string_view::npos) semi = s.size();
      const std::string_view decl = s.substr(pos, semi - pos);
      const std::size_t colon = decl.find(':');
      if (colon != std::string_view::npos) {
        std::string key = trim(decl.substr(0, colon));
        std::transform(key.begin(), key.end(), key.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
        std::string val = trim(decl.substr(colon + 1));
        const std::size_t imp = val.find("!important");
        if (imp != std::string::npos) val = trim(val.substr(0, imp));
        p[key] = val;
      }
      pos = semi + 1;
    }
  }
  return p;
}

class SvgReader {
 public:
  SvgReader(const std::string& path, const SvgOptions& opt, ImportNotes& notes)
      : path_(path), opt_(opt), notes_(notes) {}

  std::vector<Shape> run(xmlDoc* doc) {
    xmlNode* root = xmlDocGetRootElement(doc);
    if (!root || !is_svg(root) || name(root) != "svg")
      throw InputError(path_, -1, "", "not an SVG document: the root element is <" +
                                          (root ? name(root) : std::string("none")) + ">, expected <svg>");
    index_ids(root);
    std::vector<xmlNode*> stack;
    walk(root, Affine{}, Paint{}, stack, /*root=*/true);
    if (stats_.centre_approximated)
      notes_.add("arc centre irrational: centre rounded, arc within 2^-52 x the ellipse's larger semi-axis of it "
                 "(docs/formats.md)",
                 first_approx_, false);
    if (stats_.rotation_approximated)
      notes_.add("arc x-axis-rotation by a non-right angle: exact rational rotation within 2^-54 rad (docs/formats.md)",
                 first_approx_, false);
    return std::move(shapes_);
  }

 private:
  const std::string& path_;
  const SvgOptions& opt_;
  ImportNotes& notes_;
  std::vector<Shape> shapes_;
  std::unordered_map<std::string, xmlNode*> ids_;
  std::size_t elements_ = 0, segments_ = 0;
  ArcStats stats_;
  std::string first_approx_;

  static std::string name(xmlNode* n) { return reinterpret_cast<const char*>(n->name); }
  static bool is_svg(xmlNode* n) {
    return !n->ns || (n->ns->href && std::string_view(reinterpret_cast<const char*>(n->ns->href)) == kSvgNs);
  }
  static std::string label(xmlNode* n) {
    std::string s = "<" + name(n);
    if (auto id = attr(n, "id")) s += " id=\"" + *id + "\"";
    return s + "> (line " + std::to_string(xmlGetLineNo(n)) + ")";
  }
  [[noreturn]] void fail(xmlNode* n, const std::string& why) const { throw InputError(path_, -1, "", label(n) + ": " + why); }

  void index_ids(xmlNode* n) {
    for (xmlNode* c = n; c; c = c->next) {
      if (c->type != XML_ELEMENT_NODE) continue;
      if (auto id = attr(c, "id")) ids_.emplace(*id, c);
      index_ids(c->children);
    }
  }

  Paint inherit(xmlNode* n, const Paint& parent, const std::map<std::string, std::string>& p) {
    Paint out = parent;
    auto get = [&](const char* k) -> std::optional<std::string> {
      auto it = p.find(k);
      if (it == p.end() || it->second == "inherit") return std::nullopt;
      return it->second;
    };
    if (auto v = get("fill")) out.fill = *v != "none";
    if (auto v = get("stroke")) out.stroke = *v != "none";
    if (auto v = get("fill-rule")) {
      if (*v == "evenodd") out.rule = FillRule::evenodd;
      else if (*v == "nonzero") out.rule = FillRule::nonzero;
      else fail(n, "unknown fill-rule \"" + *v + "\"");
    }
    if (auto v = get("visibility")) out.hidden = *v == "hidden" || *v == "collapse";
    for (const char* k : {"clip-path", "mask", "filter"})
      if (auto v = get(k); v && *v != "none")
        notes_.add(std::string(k) + " not applied (the unclipped, unmasked geometry is read)", label(n), true);
    for (const char* k : {"marker-start", "marker-mid", "marker-end", "marker"})
      if (auto v = get(k); v && *v != "none") notes_.add("markers not imported", label(n), true);
    return out;
  }

  Affine local_transform(xmlNode* n) {
    auto t = attr(n, "transform");
    if (!t) return {};
    try {
      return parse_transform(*t, stats_, notes_, label(n));
    } catch (const SyntaxError& e) {
      fail(n, "bad transform: " + e.what);
    }
  }

  Rational number_attr(xmlNode* n, const char* a, const Rational& def) {
    auto v = attr(n, a);
    if (!v || trim(*v).empty() || trim(*v) == "auto") return def;
    try {
      return length(*v, a);
    } catch (const SyntaxError& e) {
      fail(n, e.what);
    } catch (const Unsupported& u) {
      fail(n, u.what);
    }
  }

  void walk(xmlNode* n, const Affine& parent_ctm, const Paint& parent_paint, std::vector<xmlNode*>& stack, bool root) {
    if (++elements_ > opt_.max_elements)
      fail(n, "more than " + std::to_string(opt_.max_elements) + " element instances (with <use> expanded): refused");
    if (stack.size() >= opt_.max_depth)
      fail(n, "nesting deeper than " + std::to_string(opt_.max_depth) + " (groups and <use>): refused");
    const std::string tag = name(n);
    if (!is_svg(n)) {
      const std::string_view ns = n->ns && n->ns->href ? reinterpret_cast<const char*>(n->ns->href) : "";
      if (ns == "http://www.w3.org/2001/XInclude") notes_.add("XInclude not processed (never fetched)", label(n), true);
      return;  // editor metadata (Inkscape, Illustrator, ...) draws nothing
    }
    static const std::set<std::string> silent = {"title", "desc", "metadata", "defs", "symbol", "linearGradient",
                                                 "radialGradient", "pattern", "clipPath", "mask", "marker", "filter",
                                                 "font", "font-face", "color-profile", "view", "cursor", "solidcolor"};
    if (silent.count(tag)) return;  // not rendered where they stand
    const auto props = properties(n);
    if (auto d = props.find("display"); d != props.end() && d->second == "none") {
      notes_.add("display:none element not drawn", label(n), false);
      return;
    }
    const Paint paint = inherit(n, parent_paint, props);
    Affine ctm = parent_ctm.then_inner(local_transform(n));
    stack.push_back(n);
    if (tag == "svg" || tag == "g" || tag == "a" || tag == "switch") {
      if (tag == "svg" && !root) {
        ctm = ctm.then_inner(translation(number_attr(n, "x", 0), number_attr(n, "y", 0)));
        if (attr(n, "viewBox"))
          notes_.add("nested <svg> viewBox not applied (its content is read in its parent's units)", label(n), true);
      }
      for (xmlNode* c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (tag == "switch") {
          if (!is_svg(c) || name(c) == "foreignObject" || attr(c, "requiredExtensions") || attr(c, "requiredFeatures") ||
              attr(c, "systemLanguage"))
            continue;
          notes_.add("<switch>: the first child without conditions is drawn", label(n), false);
          walk(c, ctm, paint, stack, false);
          break;
        }
        walk(c, ctm, paint, stack, false);
      }
    } else if (tag == "use") {
      use(n, ctm, paint, stack);
    } else if (tag == "path" || tag == "rect" || tag == "circle" || tag == "ellipse" || tag == "line" ||
               tag == "polyline" || tag == "polygon") {
      shape(n, tag, ctm, paint);
    } else if (tag == "style") {
      notes_.add("CSS style sheet not applied (presentation attributes and style= are)", label(n), true);
    } else if (tag == "text" || tag == "image" || tag == "foreignObject" || tag == "script" || tag == "video" ||
               tag == "audio" || tag == "iframe" || tag == "canvas") {
      notes_.add("<" + tag + "> not imported (not curve geometry bguard reads; never fetched)", label(n), true);
    } else if (tag.rfind("animate", 0) == 0 || tag == "set") {
      notes_.add("animation ignored (the static geometry is read)", label(n), true);
    } else {
      notes_.add("unknown SVG element <" + tag + "> skipped", label(n), true);
    }
    stack.pop_back();
  }

  void use(xmlNode* n, const Affine& ctm, const Paint& paint, std::vector<xmlNode*>& stack) {
    const auto ref = href(n);
    if (!ref) {
      notes_.add("<use> without href draws nothing", label(n), false);
      return;
    }
    if (ref->empty() || (*ref)[0] != '#')
      fail(n, "href \"" + *ref + "\" refers outside the document: external references are refused (never fetched)");
    const auto it = ids_.find(ref->substr(1));
    if (it == ids_.end()) {
      notes_.add("<use> of a missing id draws nothing", label(n) + " -> " + *ref, true);
      return;
    }
    xmlNode* target = it->second;
    if (std::find(stack.begin(), stack.end(), target) != stack.end())
      fail(n, "recursive <use>: " + *ref + " contains this <use> (directly or through other <use>s)");
    const Affine placed = ctm.then_inner(translation(number_attr(n, "x", 0), number_attr(n, "y", 0)));
    if (name(target) == "symbol") {
      if (attr(target, "viewBox"))
        notes_.add("<symbol> viewBox not applied (its content is read in the <use>'s units)", label(target), true);
      stack.push_back(target);
      const auto props = properties(target);
      const Paint p = inherit(target, paint, props);
      const Affine t = placed.then_inner(local_transform(target));
      for (xmlNode* c = target->children; c; c = c->next)
        if (c->type == XML_ELEMENT_NODE) walk(c, t, p, stack, false);
      stack.pop_back();
    } else {
      walk(target, placed, paint, stack, false);
    }
  }

  void shape(xmlNode* n, const std::string& tag, const Affine& ctm, const Paint& paint) {
    const std::string where = label(n);
    if (paint.hidden) {
      notes_.add("visibility:hidden shape not drawn", where, false);
      return;
    }
    if (opt_.as == ImportAs::fill) {
      if (!paint.fill) {
        if (paint.stroke) notes_.add("stroke-only shape not imported (fill mode reads filled regions)", where, true);
        else notes_.add("shape with neither fill nor stroke draws nothing", where, false);
        return;
      }
      if (paint.stroke) notes_.add("stroke not imported (its filled region is)", where, true);
    } else if (!paint.fill && !paint.stroke) {
      notes_.add("shape with neither fill nor stroke draws nothing", where, false);
      return;
    }
    std::vector<Subpath> subpaths;
    const std::size_t approx_before = stats_.centre_approximated + stats_.rotation_approximated;
    try {
      subpaths = geometry(n, tag);
    } catch (const SyntaxError& e) {
      fail(n, e.what);
    } catch (const Unsupported& u) {
      notes_.add(u.what + ": element skipped", where, true);
      return;
    }
    if ((stats_.centre_approximated + stats_.rotation_approximated) > approx_before && first_approx_.empty())
      first_approx_ = where;
    Shape s;
    s.element = where;
    s.rule = paint.rule;
    for (auto& sp : subpaths) {
      for (auto& seg : sp.segments)
        for (auto& p : seg.poles) p = ctm(p);
      segments_ += sp.segments.size();
      if (segments_ > opt_.max_segments)
        fail(n, "more than " + std::to_string(opt_.max_segments) + " segments (with <use> expanded): refused");
      if (!sp.segments.empty()) s.subpaths.push_back(std::move(sp));
    }
    if (!s.subpaths.empty()) shapes_.push_back(std::move(s));
  }

  std::vector<Subpath> geometry(xmlNode* n, const std::string& tag) {
    auto num = [&](const char* a, const Rational& def = 0) {
      auto v = attr(n, a);
      if (!v || trim(*v).empty()) return def;
      if (trim(*v) == "auto") return Rational(-1);  // resolved by the caller (rect rx / ry)
      return length(*v, a);
    };
    std::vector<Subpath> out;
    if (tag == "path") {
      auto d = attr(n, "d");
      if (!d) return out;
      return parse_path(*d, stats_);
    }
    if (tag == "line") {
      const Vec2<Rational> a{num("x1"), num("y1")}, b{num("x2"), num("y2")};
      out.push_back({{{{a, b}, {}}}, false});
      return out;
    }
    if (tag == "polyline" || tag == "polygon") {
      auto pts_text = attr(n, "points");
      const auto pts = parse_points(pts_text ? *pts_text : "");
      if (pts.size() < 2) return out;
      Subpath sp;
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) sp.segments.push_back({{pts[i], pts[i + 1]}, {}});
      if (tag == "polygon") {
        if (pts.back() != pts.front()) sp.segments.push_back({{pts.back(), pts.front()}, {}});
        sp.closed = true;
      }
      out.push_back(std::move(sp));
      return out;
    }
    ArcStats& st = stats_;
    if (tag == "circle" || tag == "ellipse") {
      const Rational cx = num("cx"), cy = num("cy");
      Rational rx, ry;
      if (tag == "circle") rx = ry = num("r");
      else {
        rx = num("rx", -1);
        ry = num("ry", -1);
        if (rx < 0) rx = ry;  // SVG 2: auto takes the other radius
        if (ry < 0) ry = rx;
      }
      if (rx < 0 || ry < 0) throw SyntaxError{"negative radius"};
      if (rx == 0 || ry == 0) return out;  // disables rendering
      // Starts at (cx + rx, cy), in the positive angle direction (SVG 2 path equivalent).
      const Vec2<Rational> p[4] = {{Rational(cx + rx), cy}, {cx, Rational(cy + ry)}, {Rational(cx - rx), cy}, {cx, Rational(cy - ry)}};
      Subpath sp;
      for (int i = 0; i < 4; ++i) arc_to(sp.segments, p[i], p[(i + 1) % 4], rx, ry, 0, false, true, st);
      sp.closed = true;
      out.push_back(std::move(sp));
      return out;
    }
    if (tag == "rect") {
      const Rational x = num("x"), y = num("y"), w = num("width"), h = num("height");
      if (w < 0 || h < 0) throw SyntaxError{"negative width or height"};
      if (w == 0 || h == 0) return out;
      Rational rx = num("rx", -1), ry = num("ry", -1);
      if (rx < 0 && ry < 0) rx = ry = 0;
      else if (rx < 0) rx = ry;
      else if (ry < 0) ry = rx;
      rx = std::min(rx, Rational(w / 2));
      ry = std::min(ry, Rational(h / 2));
      Subpath sp;
      auto line = [&](const Vec2<Rational>& a, const Vec2<Rational>& b) {
        if (a != b) sp.segments.push_back({{a, b}, {}});
      };
      auto corner = [&](const Vec2<Rational>& a, const Vec2<Rational>& b) {
        if (rx > 0 && ry > 0) arc_to(sp.segments, a, b, rx, ry, 0, false, true, st);
      };
      const Rational x1 = x + w, y1 = y + h;
      line({Rational(x + rx), y}, {Rational(x1 - rx), y});
      corner({Rational(x1 - rx), y}, {x1, Rational(y + ry)});
      line({x1, Rational(y + ry)}, {x1, Rational(y1 - ry)});
      corner({x1, Rational(y1 - ry)}, {Rational(x1 - rx), y1});
      line({Rational(x1 - rx), y1}, {Rational(x + rx), y1});
      corner({Rational(x + rx), y1}, {x, Rational(y1 - ry)});
      line({x, Rational(y1 - ry)}, {x, Rational(y + ry)});
      corner({x, Rational(y + ry)}, {Rational(x + rx), y});
      sp.closed = true;
      out.push_back(std::move(sp));
      return out;
    }
    return out;
  }
};

// libxml2 hooks while one document is parsed: no external resource is ever
// loaded (the loader refuses and records what was asked for).
thread_local std::string g_refused_url;
xmlParserInputPtr refuse_external(const char* url, const char* id, xmlParserCtxtPtr) {
  g_refused_url = url ? url : (id ? id : "(unnamed)");
  return nullptr;
}

struct ParsedDoc {
  xmlDoc* doc = nullptr;
  ~ParsedDoc() {
    if (doc) xmlFreeDoc(doc);
  }
};

}  // namespace

bool has_svg_extension(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".svg";
}

std::vector<Shape> read_svg_shapes(const std::string& path, const SvgOptions& opt, ImportNotes& notes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError("cannot read " + path + ": " + ec.message());
  if (size > opt.max_bytes)
    throw InputError(path, -1, "", "file is " + std::to_string(size) + " bytes, above the SVG import limit of " +
                                       std::to_string(opt.max_bytes) + " bytes (--max-bytes): refused unread");
  const std::string text = read_file(path);
  if (text.size() > opt.max_bytes) throw InputError(path, -1, "", "file grew above the SVG import limit while read");

  static const bool initialised = (xmlInitParser(), true);
  (void)initialised;
  const xmlExternalEntityLoader previous = xmlGetExternalEntityLoader();
  xmlSetExternalEntityLoader(refuse_external);
  g_refused_url.clear();
  xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
  if (!ctxt) {
    xmlSetExternalEntityLoader(previous);
    throw std::runtime_error("libxml2: cannot allocate a parser context");
  }
  // No XML_PARSE_NOENT (entities stay references), no XML_PARSE_DTDLOAD /
  // DTDATTR / DTDVALID (the external DTD subset is never read), no
  // XML_PARSE_HUGE (libxml2's size and amplification limits stay on),
  // XML_PARSE_NONET (no network access even for a loader that would try).
  const int options = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
  ParsedDoc parsed;
  parsed.doc = xmlCtxtReadMemory(ctxt, text.data(), int(text.size()), path.c_str(), nullptr, options);
  const bool well_formed = ctxt->wellFormed;
  std::string error;
  if (const xmlError* e = xmlCtxtGetLastError(ctxt); e && e->message && (!parsed.doc || !well_formed)) {
    error = "line " + std::to_string(e->line) + ": " + trim(e->message);
  }
  xmlFreeParserCtxt(ctxt);
  xmlSetExternalEntityLoader(previous);
  if (!g_refused_url.empty())
    throw InputError(path, -1, "", "the document asks for an external resource \"" + g_refused_url +
                                       "\": external entities and DTDs are refused (never fetched)");
  if (!parsed.doc || !well_formed)
    throw InputError(path, -1, "", "malformed XML (libxml2): " + (error.empty() ? std::string("parse failed") : error));
  if (xmlDtd* dtd = parsed.doc->intSubset)
    for (xmlNode* c = dtd->children; c; c = c->next)
      if (c->type == XML_ENTITY_DECL) {
        const auto* ent = reinterpret_cast<xmlEntity*>(c);
        if (ent->etype == XML_EXTERNAL_GENERAL_PARSED_ENTITY || ent->etype == XML_EXTERNAL_GENERAL_UNPARSED_ENTITY ||
            ent->etype == XML_EXTERNAL_PARAMETER_ENTITY)
          throw InputError(path, -1, "",
                           (xmlGetLineNo(c) > 0 ? "line " + std::to_string(xmlGetLineNo(c)) + ": " : std::string()) +
                               "external entity \"" +
                               reinterpret_cast<const char*>(ent->name) + "\" (SYSTEM \"" +
                               (ent->SystemID ? reinterpret_cast<const char*>(ent->SystemID) : "") +
                               "\"): external entities are refused (never fetched)");
      }
  SvgReader reader(path, opt, notes);
  return reader.run(parsed.doc);
}

ImportResult import_svg(const std::string& path, const SvgOptions& opt, bool run_input_checks) {
  ImportNotes notes;
  const std::vector<Shape> shapes = read_svg_shapes(path, opt, notes);
  OutlineOptions oo;
  oo.as = opt.as;
  oo.run_input_checks = run_input_checks;
  if (shapes.empty())
    throw InputError(path, -1, "", "nothing to import: no shape draws a " +
                                       std::string(opt.as == ImportAs::fill ? "filled region" : "curve") +
                                       (notes.kinds.empty() ? "" : " (" + notes.lines().front() + ")"));
  ImportResult r = outline_to_curves(shapes, path, oo);
  r.notes.merge(notes);
  return r;
}

}  // namespace bguard
