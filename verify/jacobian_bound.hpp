// Exact regularity certificate for one Bézier triangle (issue 3, item 1).
//
// Parametrisation: barycentric (la, lb, lc) over the reference triangle, with
// u = lb, v = lc (BG 2020, App. A.1: the map phi on the right triangle R).
// For a polynomial triangle of degree n with control points p_{ijk}:
//   tau_u = n sum_{|a|=n-1} (p_{a+e_b} - p_{a+e_a}) B_a,  tau_v likewise with e_c,
//   det J = cross(tau_u, tau_v), a polynomial of degree m = 2n-2 whose Bernstein
//   coefficients are c_g = n^2 sum_{a+b=g} cross(Du_a, Dv_b) M(a) M(b) / M(g),
//   M the multinomial coefficient (products of the net's difference vectors,
//   BG Sec. 3.6 / Prop. 3.9 uses the same difference vectors).
// For a rational triangle with positive weights (RBG 2022, Sec. 4: p = h o p*,
// p* the polynomial homogeneous triangle in R^3), det J_p = det[P, P_u, P_v] / W^3.
// By Euler's identity det[P, P_u, P_v] = det[P_a, P_b, P_c] / n (P_x = dP/dl_x),
// a polynomial of degree m = 3n-3; we bound E = det[P_a, P_b, P_c] / n = W^3 det J,
// which has the sign of det J. Its coefficients are
//   E_g = n^2 sum_{a+b+c=g} det3(P*_{a+e_a}, P*_{b+e_b}, P*_{c+e_c}) M(a)M(b)M(c)/M(g).
// For W == 1 this is exactly the polynomial det J.
//
// Certificate (Bernstein coefficients bound the polynomial on the triangle from
// below by their minimum; corner coefficients are the corner values):
//   * all coefficients > 0: certified regular;
//   * a corner coefficient <= 0 (of the element or of a sub-triangle): certified
//     irregular (det J <= 0 at that point);
//   * otherwise the coefficient net is subdivided exactly (de Casteljau
//     bisection of the edge opposite the newest vertex), up to
//     `max_subdivisions` bisections per element; then "undecided".
// Fast path: the coefficients are first enclosed in interval arithmetic
// (CGAL::Interval_nt, directed rounding) from intervals enclosing the control
// points; if every enclosure is > 0 the element is certified regular without
// any exact arithmetic. Second stage (polynomial): the same coefficients in
// fixed-point integers relative to the element's own size with a rigorous
// error bound (no gcd: certifies tiny and thin elements, e.g. in a 1e-30
// degree corner, where doubles cannot). Otherwise the exact coefficients are
// computed.
// Rational elements have the same two stages on E (jacobian_bound.cpp): the
// homogeneous net is first translated to the element's first control point,
// H_q = (w_q (x_q - x_0), w_q (y_q - y_0), w_q), a linear map of determinant 1
// that leaves every det3, hence every E_g, exactly unchanged; then (1) double
// intervals on enclosures of the exact inputs and (2) integers at 128 / 512 bits
// relative to the element (floored coordinates and weights, exact integer
// det3 sums, an a-priori bound on the flooring error). Either stage decides
// "regular" (every coefficient certainly > 0) or "irregular" (a corner
// coefficient certainly < 0: W > 0, so det J < 0 at that corner); otherwise
// the exact coefficients (and exact subdivision) decide, as before. A
// coefficient that is exactly 0 is never decided by a filter.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh.hpp"
#include "core/rational.hpp"

namespace bguard::verify {

enum class ElementStatus { certified_regular, certified_irregular, undecided };
const char* to_string(ElementStatus s);

struct JacobianBoundOptions {
  /// Bisections per element before giving up with "undecided". Each bisection
  /// costs O(m^3) exact additions (m = degree of det J).
  std::size_t max_subdivisions = 4096;
  bool use_filter = true;  ///< interval filter before exact arithmetic
};

/// Counters for the report (summed over elements).
struct JacobianStats {
  std::size_t filter_calls = 0;
  std::size_t filter_certified = 0;   ///< elements decided by the double filter alone (rational: regular or irregular)
  std::size_t fixed_point_certified = 0;  ///< elements decided by the fixed-point stage (tiny or thin elements)
  std::size_t exact_fallbacks = 0;    ///< elements whose exact coefficients were computed
  std::size_t subdivisions = 0;
  void operator+=(const JacobianStats& o) {
    filter_calls += o.filter_calls; filter_certified += o.filter_certified;
    fixed_point_certified += o.fixed_point_certified;
    exact_fallbacks += o.exact_fallbacks; subdivisions += o.subdivisions;
  }
};

struct ElementBound {
  ElementStatus status = ElementStatus::undecided;
  /// A rigorous lower bound of det J (rational: of W^3 det J) over the element,
  /// as a double rounded toward -infinity. For the exact path it is the exact
  /// minimum coefficient over the final subdivision rounded down; for the
  /// filter paths the lower end of the smallest coefficient enclosure.
  double lower_bound = 0;
  std::size_t subdivisions = 0;
  bool exact = false;             ///< decided by exact arithmetic (not the filter)
  bool nonpositive_weight = false;  ///< rational: some weight <= 0 (status irregular)
  /// Irregular elements decided by the exact path: a point where det J <= 0
  /// (rational: W^3 det J <= 0), as barycentric (la, lb, lc) = (1-u-v, u, v),
  /// and the exact value there. It is a corner of the element or of the
  /// sub-triangle of the subdivision whose corner coefficient (= the value at
  /// that corner) was found <= 0. The rational filters' irregular verdicts
  /// (a corner coefficient certainly < 0) carry no witness.
  bool has_witness = false;
  std::array<Rational, 3> witness;
  Rational witness_value;
};

/// Degree of the polynomial whose sign is certified: 2n-2 (polynomial) or 3n-3 (rational).
int det_degree(int n, bool rational);

/// Exact Bernstein coefficients of det J (rational: of W^3 det J) of triangle t,
/// (m+1)(m+2)/2 values in the layout of core/mesh.hpp with degree m = det_degree.
/// Precondition: t < mesh.triangles.size(); rational iff !mesh.weights.empty().
std::vector<Rational> det_coefficients(const Mesh<Rational>& mesh, std::size_t t);

/// The certificate above applied to a coefficient net of degree m (consumed).
ElementBound bound_from_coefficients(std::vector<Rational> coeffs, int m, const JacobianBoundOptions& opt,
                                     std::size_t* subdivisions_out = nullptr);

/// Full per-element certificate (filter, then exact). Thread-compatible.
ElementBound jacobian_bound(const Mesh<Rational>& mesh, std::size_t t, const JacobianBoundOptions& opt = {},
                            JacobianStats* stats = nullptr);

// --- the same certificate on one control net (shared library bguard_jacobian) ---
// The mesh optimiser (optimize/) certifies every element it accepts with these
// entry points: the verifier's bound code, not its verdict (issue 12).

/// One element's net of degree n: (n+1)(n+2)/2 control points in the layout of
/// core/mesh.hpp and, for a rational element, as many weights (nullptr:
/// polynomial). The certificate of jacobian_bound(mesh, t) for that net.
ElementBound jacobian_bound(int n, const Vec2<Rational>* p, const Rational* w, const JacobianBoundOptions& opt = {},
                            JacobianStats* stats = nullptr);
std::vector<Rational> det_coefficients(int n, const Vec2<Rational>* p, const Rational* w);

/// A closed interval [lo, hi] of doubles that contains an exact number.
struct Enclosure {
  double lo = 0, hi = 0;
};

/// The first (double interval) stage alone, on enclosures of the control
/// points (and weights; nullptr for a polynomial element): +1 every Bernstein
/// coefficient of det J (rational: of W^3 det J) is certainly > 0, so the
/// element is certified regular (*lower_bound: a rigorous lower bound of det J);
/// -1 a corner coefficient is certainly < 0 (certified irregular); 0 undecided
/// (the caller then runs jacobian_bound on the exact net). A point interval
/// [d, d] encloses the double d itself, so a net of doubles needs no rational.
int jacobian_filter(int n, const Enclosure* x, const Enclosure* y, const Enclosure* w, double* lower_bound = nullptr);

/// Exact value of a Bernstein polynomial of degree m at barycentric (la, lb, lc).
Rational evaluate_bernstein(const std::vector<Rational>& coeffs, int m, const Rational& la, const Rational& lb,
                            const Rational& lc);

/// Exact integral of det J over the reference right triangle R (= the signed
/// area of the element image) from polynomial coefficients: sum c_g / ((m+1)(m+2)).
Rational integral_of_bernstein(const std::vector<Rational>& coeffs, int m);

/// Largest representable double <= q (rounding toward -infinity).
double round_down(const Rational& q);

}  // namespace bguard::verify
