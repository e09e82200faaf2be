// Curve-edge control points as a function of the end parameters (BG 2020
// App. C.1: "vertices in the interior of such a curve are allowed to slide
// along the curve only ... derivatives ... taken w.r.t. parameter t"): the edge
// on [t0, t1] is always the restriction of the input curve to that interval,
// in the canonical form the verifier checks (docs/formats.md):
//  * polynomial curve: restrict_to(poles, t0, t1) elevated to the mesh degree
//    n, unit weights (rational meshes);
//  * rational curve (degree k, k + 1 <= n): the unit-end-weight form of the
//    homogeneous restriction elevated to n - 1 (core/rational_bezier.hpp),
//    points and weights.
// Two versions: canonical_piece() exactly (core's de Casteljau on rationals,
// used for every net that is certified or written), and piece_in<T>() in any
// number type from double copies of the curve (the energy and its
// derivatives by automatic differentiation; never certified or written).
#pragma once

#include <vector>

#include "core/bezier.hpp"
#include "core/curve_set.hpp"
#include "core/rational_bezier.hpp"

namespace bguard::opt {

/// An edge's control points (in edge direction) and weights (empty: unit).
struct ExactPiece {
  std::vector<Vec2<Rational>> p;
  std::vector<Rational> w;
};

/// The canonical edge on [t0, t1] (reversed when t0 > t1) of curve c at mesh
/// degree n; weights only when `rational_mesh`. Precondition: the degree fits
/// (degree_fits()).
ExactPiece canonical_piece(const InputCurve& c, const Rational& t0, const Rational& t1, int n, bool rational_mesh);

/// Whether curve c can be an edge of a degree-n mesh (polynomial: degree <= n;
/// rational: degree + 1 <= n, the unit-end-weight form's degree).
bool degree_fits(const InputCurve& c, int n);

/// Point c(t) exactly (rational curves: X(t) / W(t)).
Vec2<Rational> curve_point(const InputCurve& c, const Rational& t);

/// Double copies of a curve's homogeneous control points (w x, w y, w).
struct CurveDoubles {
  std::vector<double> hx, hy, hw;
  bool rational = false;
};
CurveDoubles curve_doubles(const InputCurve& c);

/// piece_in: the canonical piece in number type T (x, y, w of n + 1 points;
/// w is 1 for polynomial curves).
template <class T, class Coeffs = CurveDoubles>
void piece_in(const Coeffs& c, const T& t0, const T& t1, int n, T* x, T* y, T* w) {
  const int k = int(c.hw.size()) - 1;
  // Blossom values b[t0^(k-i), t1^i] of the homogeneous curve: the restriction's points.
  std::vector<T> X(std::size_t(k + 1)), Y(X.size()), W(X.size()), ax(X.size()), ay(X.size()), aw(X.size());
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; j <= k; ++j) ax[j] = T(c.hx[j]), ay[j] = T(c.hy[j]), aw[j] = T(c.hw[j]);
    for (int r = 1; r <= k; ++r) {
      const T& t = r <= i ? t1 : t0;
      const T u = 1.0 - t;
      for (int j = 0; j + r <= k; ++j) {
        ax[j] = u * ax[j] + t * ax[j + 1];
        ay[j] = u * ay[j] + t * ay[j + 1];
        aw[j] = u * aw[j] + t * aw[j + 1];
      }
    }
    X[i] = ax[0], Y[i] = ay[0], W[i] = aw[0];
  }
  int d = k;
  if (c.rational) {
    // Unit-end-weight form: times f(t) = (1 - t) W(1) + t W(0), over W(0) W(1).
    const T f0 = W[k], f1 = W[0], s = f1 * f0;
    std::vector<T> X2(std::size_t(k + 2)), Y2(X2.size()), W2(X2.size());
    for (int j = 0; j <= k + 1; ++j) {
      T vx(0.0), vy(0.0), vw(0.0);
      if (j <= k) {
        const double a = double(k + 1 - j) / double(k + 1);
        vx += a * f0 * X[j], vy += a * f0 * Y[j], vw += a * f0 * W[j];
      }
      if (j >= 1) {
        const double a = double(j) / double(k + 1);
        vx += a * f1 * X[j - 1], vy += a * f1 * Y[j - 1], vw += a * f1 * W[j - 1];
      }
      X2[j] = vx / s, Y2[j] = vy / s, W2[j] = vw / s;
    }
    X.swap(X2), Y.swap(Y2), W.swap(W2);
    d = k + 1;
  }
  // Degree elevation (homogeneous) to n.
  while (d < n) {
    std::vector<T> X2(std::size_t(d + 2)), Y2(X2.size()), W2(X2.size());
    X2[0] = X[0], Y2[0] = Y[0], W2[0] = W[0];
    X2[d + 1] = X[d], Y2[d + 1] = Y[d], W2[d + 1] = W[d];
    for (int i = 1; i <= d; ++i) {
      const double a = double(i) / double(d + 1);
      X2[i] = a * X[i - 1] + (1 - a) * X[i];
      Y2[i] = a * Y[i - 1] + (1 - a) * Y[i];
      W2[i] = a * W[i - 1] + (1 - a) * W[i];
    }
    X.swap(X2), Y.swap(Y2), W.swap(W2);
    ++d;
  }
  for (int i = 0; i <= n; ++i) {
    x[i] = X[i] / W[i];
    y[i] = Y[i] / W[i];
    w[i] = c.rational ? W[i] : T(1.0);
  }
}

/// c(t) in number type T.
template <class T, class Coeffs = CurveDoubles>
void curve_point_in(const Coeffs& c, const T& t, T* x, T* y) {
  const int k = int(c.hw.size()) - 1;
  std::vector<T> ax(std::size_t(k + 1)), ay(ax.size()), aw(ax.size());
  for (int j = 0; j <= k; ++j) ax[j] = T(c.hx[j]), ay[j] = T(c.hy[j]), aw[j] = T(c.hw[j]);
  const T u = 1.0 - t;
  for (int r = 1; r <= k; ++r)
    for (int j = 0; j + r <= k; ++j) {
      ax[j] = u * ax[j] + t * ax[j + 1];
      ay[j] = u * ay[j] + t * ay[j + 1];
      aw[j] = u * aw[j] + t * aw[j + 1];
    }
  *x = ax[0] / aw[0];
  *y = ay[0] / aw[0];
}

}  // namespace bguard::opt
