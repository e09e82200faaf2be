#include "verify/jacobian_bound.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <queue>

#include "verify/interval_util.hpp"

namespace bguard::verify {

const char* to_string(ElementStatus s) {
  switch (s) {
    case ElementStatus::certified_regular: return "certified_regular";
    case ElementStatus::certified_irregular: return "certified_irregular";
    case ElementStatus::undecided: return "undecided";
  }
  return "?";
}

int det_degree(int n, bool rational) { return rational ? 3 * n - 3 : 2 * n - 2; }

namespace {

using I = CGAL::Interval_nt<false>;

/// Multi-indices of degree d in the documented layout, with multinomials.
struct Simplex {
  int d = 0;
  std::vector<std::array<int, 3>> idx;   // (i, j, k) at each layout position
  std::vector<mpz_class> multinomial;    // d! / (i! j! k!)
  explicit Simplex(int d_) : d(d_) {
    idx.resize(triangle_point_count(d));
    multinomial.resize(idx.size());
    for (int i = d; i >= 0; --i)
      for (int j = d - i; j >= 0; --j) {
        const std::size_t p = bernstein_index(d, i, j);
        idx[p] = {i, j, d - i - j};
        mpz_class f, a, b, c;
        mpz_fac_ui(f.get_mpz_t(), d);
        mpz_fac_ui(a.get_mpz_t(), i);
        mpz_fac_ui(b.get_mpz_t(), j);
        mpz_fac_ui(c.get_mpz_t(), d - i - j);
        multinomial[p] = f / (a * b * c);
      }
  }
  std::size_t at(int i, int j) const { return bernstein_index(d, i, j); }
};

/// Product tables for the det J coefficient formulas of degree-n triangles.
struct Tables {
  int n = 1;
  Simplex s1{0}, sn{0}, sm{0}, sr{0};  // degree n-1, n, 2n-2, 3n-3
  // Polynomial: pairs (a, b) of degree n-1 -> g = a+b of degree 2n-2, weight M(a)M(b).
  std::vector<std::uint32_t> pair_g;
  std::vector<mpz_class> pair_w;
  std::vector<double> pair_wd;  // exact double copy when all weights < 2^53
  bool weights_exact_double = true;
  std::vector<Rational> scale_m;   // n^2 / M(g) for degree 2n-2
  std::vector<I> scale_m_i;        // enclosure of n^2 / M(g)
  // index into the degree-n net of a + e_a, a + e_b, a + e_c for each a of degree n-1
  std::vector<std::array<std::uint32_t, 3>> up;
  explicit Tables(int n_) : n(n_), s1(n_ - 1), sn(n_), sm(2 * n_ - 2), sr(3 * n_ - 3) {
    const std::size_t N1 = s1.idx.size();
    up.resize(N1);
    for (std::size_t a = 0; a < N1; ++a) {
      auto [i, j, k] = s1.idx[a];
      up[a] = {std::uint32_t(sn.at(i + 1, j)), std::uint32_t(sn.at(i, j + 1)), std::uint32_t(sn.at(i, j))};
    }
    pair_g.resize(N1 * N1);
    pair_w.resize(N1 * N1);
    pair_wd.resize(N1 * N1);
    for (std::size_t a = 0; a < N1; ++a)
      for (std::size_t b = 0; b < N1; ++b) {
        const auto& x = s1.idx[a];
        const auto& y = s1.idx[b];
        pair_g[a * N1 + b] = std::uint32_t(sm.at(x[0] + y[0], x[1] + y[1]));
        pair_w[a * N1 + b] = s1.multinomial[a] * s1.multinomial[b];
        if (mpz_sizeinbase(pair_w[a * N1 + b].get_mpz_t(), 2) > 53) weights_exact_double = false;
        pair_wd[a * N1 + b] = pair_w[a * N1 + b].get_d();
      }
    scale_m.resize(sm.idx.size());
    scale_m_i.resize(sm.idx.size());
    for (std::size_t g = 0; g < sm.idx.size(); ++g) {
      scale_m[g] = Rational(n * n) / Rational(sm.multinomial[g]);
      scale_m_i[g] = enclose(scale_m[g]);
    }
  }
};

const Tables& tables(int n) {
  static std::mutex mu;
  static std::map<int, std::unique_ptr<Tables>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<Tables>(n);
  return *slot;
}

// --- polynomial coefficients ---------------------------------------------

std::vector<Rational> poly_coefficients(const Tables& T, const Vec2<Rational>* p) {
  const std::size_t N1 = T.s1.idx.size();
  std::vector<Vec2<Rational>> du(N1), dv(N1);
  for (std::size_t a = 0; a < N1; ++a) {
    du[a] = p[T.up[a][1]] - p[T.up[a][0]];
    dv[a] = p[T.up[a][2]] - p[T.up[a][0]];
  }
  std::vector<Rational> c(T.sm.idx.size());
  Rational cr;
  for (std::size_t a = 0; a < N1; ++a)
    for (std::size_t b = 0; b < N1; ++b) {
      cr = du[a].x * dv[b].y - du[a].y * dv[b].x;
      if (sgn(cr) == 0) continue;
      c[T.pair_g[a * N1 + b]] += cr * Rational(T.pair_w[a * N1 + b]);
    }
  for (std::size_t g = 0; g < c.size(); ++g) c[g] *= T.scale_m[g];
  return c;
}

/// Interval enclosures of the polynomial coefficients from enclosures of the
/// control points (px, py). Returns false when an input does not fit the
/// filter (non-finite), in which case the caller uses exact arithmetic.
/// Precondition: rounding mode upward (Protect_FPU_rounding).
bool poly_coefficients_filtered(const Tables& T, const I* px, const I* py, std::vector<I>& c) {
  if (!T.weights_exact_double) return false;
  const std::size_t Nn = T.sn.idx.size(), N1 = T.s1.idx.size();
  for (std::size_t q = 0; q < Nn; ++q)
    if (!CGAL::is_finite(px[q]) || !CGAL::is_finite(py[q])) return false;
  thread_local std::vector<I> dux, duy, dvx, dvy;
  dux.resize(N1); duy.resize(N1); dvx.resize(N1); dvy.resize(N1);
  for (std::size_t a = 0; a < N1; ++a) {
    dux[a] = px[T.up[a][1]] - px[T.up[a][0]];
    duy[a] = py[T.up[a][1]] - py[T.up[a][0]];
    dvx[a] = px[T.up[a][2]] - px[T.up[a][0]];
    dvy[a] = py[T.up[a][2]] - py[T.up[a][0]];
  }
  c.assign(T.sm.idx.size(), I(0));
  for (std::size_t a = 0; a < N1; ++a)
    for (std::size_t b = 0; b < N1; ++b) {
      const I cr = dux[a] * dvy[b] - duy[a] * dvx[b];
      c[T.pair_g[a * N1 + b]] += cr * I(T.pair_wd[a * N1 + b]);
    }
  for (std::size_t g = 0; g < c.size(); ++g) c[g] *= T.scale_m_i[g];
  return true;
}

/// The same from the exact control points (each enclosed first).
bool poly_coefficients_filtered(const Tables& T, const Vec2<Rational>* p, std::vector<I>& c) {
  const std::size_t Nn = T.sn.idx.size();
  thread_local std::vector<I> px, py;
  px.resize(Nn); py.resize(Nn);
  for (std::size_t q = 0; q < Nn; ++q) {
    px[q] = enclose(p[q].x);
    py[q] = enclose(p[q].y);
  }
  return poly_coefficients_filtered(T, px.data(), py.data(), c);
}

/// Second filter stage, for elements too small or too thin for doubles (e.g.
/// deep in a 1e-30 degree corner, BG Fig. 19): fixed-point integers relative
/// to the element's own size, with a rigorous error bound, and no gcd (the
/// exact path's cost is mostly the canonicalisation of huge fractions).
/// Each coordinate x becomes X = floor(x 2^k); a difference of two is then
/// (x' - x) 2^k - delta with |delta| < 1, so with D = DX, E = DY of the two
/// difference vectors, |cross_exact 2^2k - cross(D, E)| < |D.x| + |E.y| + |D.y|
/// + |E.x| + 2, summed with the (positive integer) pair weights. k is set
/// `bits` above the element's size. Returns +1 if every coefficient is
/// certainly > 0 (lower bound in *lb), -1 if a corner coefficient is certainly
/// < 0, 0 if undecided at this precision.
int poly_coefficients_fixed_point(const Tables& T, const Vec2<Rational>* p, long bits, double* lb) {
  const std::size_t Nn = T.sn.idx.size(), N1 = T.s1.idx.size();
  // Element scale: the largest coordinate difference, located with a coarse
  // pass (64 bits below the largest coordinate) and refined if it is tiny.
  long emax = -100000;
  for (std::size_t q = 0; q < Nn; ++q)
    for (const Rational* v : {&p[q].x, &p[q].y})
      if (sgn(*v) != 0)
        emax = std::max(emax, long(mpz_sizeinbase(v->get_num_mpz_t(), 2)) - long(mpz_sizeinbase(v->get_den_mpz_t(), 2)) + 1);
  if (emax == -100000) return 0;  // all zero: degenerate
  thread_local std::vector<mpz_class> X, Y;
  X.resize(Nn);
  Y.resize(Nn);
  auto scale_all = [&](long k) {
    for (std::size_t q = 0; q < Nn; ++q) {
      for (int c = 0; c < 2; ++c) {
        const Rational& v = c == 0 ? p[q].x : p[q].y;
        mpz_class& out = c == 0 ? X[q] : Y[q];
        mpz_class num = v.get_num();
        if (k >= 0) mpz_mul_2exp(num.get_mpz_t(), num.get_mpz_t(), mp_bitcnt_t(k));
        mpz_class den = v.get_den();
        if (k < 0) mpz_mul_2exp(den.get_mpz_t(), den.get_mpz_t(), mp_bitcnt_t(-k));
        mpz_fdiv_q(out.get_mpz_t(), num.get_mpz_t(), den.get_mpz_t());
      }
    }
  };
  // Differences of dbits bits at resolution 2^-k: rescale until they have
  // at least `bits` bits (an element below the resolution shows dbits = 0
  // and needs more than one step; a net of coincident points never gets there).
  long k = 64 - emax;
  for (int round = 0;; ++round) {
    scale_all(k);
    long dbits = 0;
    mpz_class d;
    for (std::size_t q = 1; q < Nn; ++q) {
      d = X[q] - X[0];
      dbits = std::max(dbits, long(mpz_sizeinbase(d.get_mpz_t(), 2)) - (sgn(d) == 0));
      d = Y[q] - Y[0];
      dbits = std::max(dbits, long(mpz_sizeinbase(d.get_mpz_t(), 2)) - (sgn(d) == 0));
    }
    if (dbits >= bits) break;
    if (round == 4) return 0;
    k += bits - dbits;
  }
  thread_local std::vector<mpz_class> dux, duy, dvx, dvy, S, E;
  dux.resize(N1); duy.resize(N1); dvx.resize(N1); dvy.resize(N1);
  for (std::size_t a = 0; a < N1; ++a) {
    dux[a] = X[T.up[a][1]] - X[T.up[a][0]];
    duy[a] = Y[T.up[a][1]] - Y[T.up[a][0]];
    dvx[a] = X[T.up[a][2]] - X[T.up[a][0]];
    dvy[a] = Y[T.up[a][2]] - Y[T.up[a][0]];
  }
  S.assign(T.sm.idx.size(), mpz_class(0));
  E.assign(T.sm.idx.size(), mpz_class(0));
  mpz_class cr, err, t;
  for (std::size_t a = 0; a < N1; ++a)
    for (std::size_t b = 0; b < N1; ++b) {
      const mpz_class& w = T.pair_w[a * N1 + b];
      const std::size_t g = T.pair_g[a * N1 + b];
      cr = dux[a] * dvy[b];
      mpz_submul(cr.get_mpz_t(), duy[a].get_mpz_t(), dvx[b].get_mpz_t());
      mpz_addmul(S[g].get_mpz_t(), w.get_mpz_t(), cr.get_mpz_t());
      err = abs(dux[a]);
      t = abs(dvy[b]); err += t;
      t = abs(duy[a]); err += t;
      t = abs(dvx[b]); err += t;
      err += 2;
      mpz_addmul(E[g].get_mpz_t(), w.get_mpz_t(), err.get_mpz_t());
    }
  bool all_positive = true;
  for (std::size_t g = 0; g < S.size(); ++g)
    if (!(S[g] > E[g])) { all_positive = false; break; }
  if (all_positive) {
    // c_g = scale_m[g] * (sum) / 2^2k >= scale_m[g] * (S - E) / 2^2k.
    double m = std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < S.size(); ++g) {
      Rational v(mpz_class(S[g] - E[g]));
      if (2 * k >= 0) mpq_div_2exp(v.get_mpq_t(), v.get_mpq_t(), mp_bitcnt_t(2 * k));
      else mpq_mul_2exp(v.get_mpq_t(), v.get_mpq_t(), mp_bitcnt_t(-2 * k));
      v *= T.scale_m[g];
      m = std::min(m, enclose(v).inf());
    }
    *lb = m;
    return +1;
  }
  const int m = T.sm.d;
  for (const std::size_t g : {T.sm.at(m, 0), T.sm.at(0, m), T.sm.at(0, 0)}) {
    mpz_class neg = -S[g];
    if (neg > E[g]) return -1;
  }
  return 0;
}

// --- rational coefficients (homogeneous, degree 3n-3) --------------------

std::vector<Rational> rational_coefficients(const Tables& T, const Vec2<Rational>* p, const Rational* w) {
  const std::size_t Nn = T.sn.idx.size(), N1 = T.s1.idx.size();
  std::vector<std::array<Rational, 3>> h(Nn);
  for (std::size_t q = 0; q < Nn; ++q) h[q] = {w[q] * p[q].x, w[q] * p[q].y, w[q]};
  const int n = T.n;
  std::vector<Rational> c(T.sr.idx.size());
  Rational det, m01, m02, m12;
  for (std::size_t a = 0; a < N1; ++a) {
    const auto& A = h[T.up[a][0]];
    for (std::size_t b = 0; b < N1; ++b) {
      const auto& B = h[T.up[b][1]];
      // 2x2 minors of columns A, B for the expansion along the third column.
      m01 = A[0] * B[1] - A[1] * B[0];
      m02 = A[0] * B[2] - A[2] * B[0];
      m12 = A[1] * B[2] - A[2] * B[1];
      const mpz_class wab = T.s1.multinomial[a] * T.s1.multinomial[b];
      for (std::size_t e = 0; e < N1; ++e) {
        const auto& C = h[T.up[e][2]];
        det = C[2] * m01 - C[1] * m02 + C[0] * m12;
        if (sgn(det) == 0) continue;
        const auto& x = T.s1.idx[a];
        const auto& y = T.s1.idx[b];
        const auto& z = T.s1.idx[e];
        const std::size_t g = T.sr.at(x[0] + y[0] + z[0], x[1] + y[1] + z[1]);
        c[g] += det * Rational(wab * T.s1.multinomial[e]);
      }
    }
  }
  for (std::size_t g = 0; g < c.size(); ++g) c[g] *= Rational(n * n) / Rational(T.sr.multinomial[g]);
  return c;
}

// --- rational filters ------------------------------------------------------
//
// Both stages work on the homogeneous net translated to the element's first
// control point p_0: H_q = (w_q (x_q - x_0), w_q (y_q - y_0), w_q). That is
// L P*_q with L = [[1, 0, -x_0], [0, 1, -y_0], [0, 0, 1]], det L = 1, so every
// det3 and hence every coefficient E_g is unchanged (exactly), while the
// entries are of the element's size rather than of its distance from the
// origin (no cancellation between the coordinates' leading digits).

/// Tables of the rational formula, O(N1 N(2n-2)) in size: the triple (a, b, e)
/// of degree n-1 has weight M(a) M(b) M(e) = pair_w[a N1 + b] M(e) and index
/// g = gg[pair_g[a N1 + b] N1 + e] of degree 3n-3; per g the sum of the
/// weights of its triples.
struct RationalTables {
  std::vector<std::uint32_t> gg;
  std::vector<unsigned long> m1;  // M(e), degree n-1
  std::vector<double> m1d;        // exact double copy
  std::vector<I> pair_wi;         // enclosure of M(a) M(b)
  bool fits = true;               // every M(e) < 2^53 (exact double, fits unsigned long)
  std::vector<mpz_class> g_weight_sum;
  std::vector<Rational> scale;    // n^2 / M(g), degree 3n-3
  std::vector<I> scale_i;         // its enclosure
  explicit RationalTables(const Tables& T) {
    const std::size_t N1 = T.s1.idx.size(), N2 = T.sm.idx.size();
    m1.resize(N1);
    m1d.resize(N1);
    for (std::size_t e = 0; e < N1; ++e) {
      const mpz_class& m = T.s1.multinomial[e];
      if (mpz_sizeinbase(m.get_mpz_t(), 2) > 53 || !mpz_fits_ulong_p(m.get_mpz_t())) fits = false;
      m1[e] = fits ? mpz_get_ui(m.get_mpz_t()) : 0;
      m1d[e] = m.get_d();
    }
    pair_wi.resize(N1 * N1);
    std::vector<mpz_class> pair_sum(N2);  // sum of M(a) M(b) over the pairs of each degree-(2n-2) index
    for (std::size_t ab = 0; ab < N1 * N1; ++ab) {
      pair_wi[ab] = enclose(Rational(T.pair_w[ab]));
      pair_sum[T.pair_g[ab]] += T.pair_w[ab];
    }
    gg.resize(N2 * N1);
    g_weight_sum.assign(T.sr.idx.size(), mpz_class(0));
    for (std::size_t pg = 0; pg < N2; ++pg)
      for (std::size_t e = 0; e < N1; ++e) {
        const auto& x = T.sm.idx[pg];
        const auto& z = T.s1.idx[e];
        const std::size_t g = T.sr.at(x[0] + z[0], x[1] + z[1]);
        gg[pg * N1 + e] = std::uint32_t(g);
        g_weight_sum[g] += pair_sum[pg] * T.s1.multinomial[e];
      }
    scale.resize(T.sr.idx.size());
    scale_i.resize(T.sr.idx.size());
    for (std::size_t k = 0; k < scale.size(); ++k) {
      scale[k] = Rational(T.n * T.n) / Rational(T.sr.multinomial[k]);
      scale_i[k] = enclose(scale[k]);
    }
  }
};

const RationalTables& rational_tables(int n) {
  static std::mutex mu;
  static std::map<int, std::unique_ptr<RationalTables>> cache;
  const Tables& T = tables(n);
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<RationalTables>(T);
  return *slot;
}

/// Outcome of a filter stage: +1 every coefficient certainly > 0, -1 a corner
/// coefficient certainly < 0 (det J < 0 at that corner: W > 0 there), 0
/// undecided at this precision. *lb: a rigorous lower bound (rounded down) of
/// the smallest coefficient (when the stage decided).
struct FilterOutcome {
  int sign = 0;
  double lb = 0;
};

/// First stage: the coefficients E_g in double interval arithmetic
/// (CGAL::Interval_nt, upward rounding set by the caller) from enclosures of
/// the exact inputs; the translation is done in intervals too, so [x_q] - [x_0]
/// encloses x_q - x_0 and [w_q] ([x_q] - [x_0]) encloses w_q (x_q - x_0).
FilterOutcome rational_coefficients_filtered(const Tables& T, const RationalTables& R, const I* px, const I* py,
                                             const I* pw) {
  FilterOutcome out;
  if (!R.fits) return out;
  const std::size_t Nn = T.sn.idx.size(), N1 = T.s1.idx.size();
  thread_local std::vector<std::array<I, 3>> h;
  thread_local std::vector<I> c;
  h.resize(Nn);
  const I x0 = px[0], y0 = py[0];
  for (std::size_t q = 0; q < Nn; ++q) {
    const I wq = pw[q];
    h[q] = q == 0 ? std::array<I, 3>{I(0), I(0), wq}  // x_0 - x_0 = 0 exactly
                  : std::array<I, 3>{wq * (px[q] - x0), wq * (py[q] - y0), wq};
    for (const I& v : h[q])
      if (!CGAL::is_finite(v)) return out;
  }
  c.assign(T.sr.idx.size(), I(0));
  for (std::size_t a = 0; a < N1; ++a) {
    const auto& A = h[T.up[a][0]];
    for (std::size_t b = 0; b < N1; ++b) {
      const auto& B = h[T.up[b][1]];
      // The 2x2 minors of A, B (times M(a) M(b)) for the expansion along C.
      const I wab = R.pair_wi[a * N1 + b];
      const I m01 = (A[0] * B[1] - A[1] * B[0]) * wab;
      const I m02 = (A[0] * B[2] - A[2] * B[0]) * wab;
      const I m12 = (A[1] * B[2] - A[2] * B[1]) * wab;
      const std::uint32_t* g = &R.gg[std::size_t(T.pair_g[a * N1 + b]) * N1];
      for (std::size_t e = 0; e < N1; ++e) {
        const auto& C = h[T.up[e][2]];
        c[g[e]] += (C[2] * m01 - C[1] * m02 + C[0] * m12) * I(R.m1d[e]);
      }
    }
  }
  double lb = std::numeric_limits<double>::infinity();
  bool all_positive = true;
  for (std::size_t g = 0; g < c.size(); ++g) {
    c[g] *= R.scale_i[g];
    if (!(c[g].inf() > 0)) all_positive = false;
    lb = std::min(lb, c[g].inf());  // NaN-free: inputs finite, weights finite
  }
  if (all_positive) return {+1, lb};
  const int m = T.sr.d;
  for (const std::size_t g : {T.sr.at(m, 0), T.sr.at(0, m), T.sr.at(0, 0)})
    if (c[g].sup() < 0) return {-1, lb};
  return out;
}

/// The same from the exact net (each number enclosed first).
FilterOutcome rational_coefficients_filtered(const Tables& T, const RationalTables& R, const Vec2<Rational>* p,
                                             const Rational* w) {
  const std::size_t Nn = T.sn.idx.size();
  thread_local std::vector<I> px, py, pw;
  px.resize(Nn); py.resize(Nn); pw.resize(Nn);
  for (std::size_t q = 0; q < Nn; ++q) {
    px[q] = enclose(p[q].x);
    py[q] = enclose(p[q].y);
    pw[q] = enclose(w[q]);
  }
  return rational_coefficients_filtered(T, R, px.data(), py.data(), pw.data());
}

/// floor(v 2^s) (s may be negative).
void floor_scaled(mpz_class& out, const Rational& v, long s) {
  if (s >= 0) {
    mpz_mul_2exp(out.get_mpz_t(), v.get_num_mpz_t(), mp_bitcnt_t(s));
    mpz_fdiv_q(out.get_mpz_t(), out.get_mpz_t(), v.get_den_mpz_t());
  } else {
    mpz_class den;
    mpz_mul_2exp(den.get_mpz_t(), v.get_den_mpz_t(), mp_bitcnt_t(-s));
    mpz_fdiv_q(out.get_mpz_t(), v.get_num_mpz_t(), den.get_mpz_t());
  }
}

/// floor(log2 |v|) within one (v != 0): the position of the leading bit.
long log2_estimate(const Rational& v) {
  return long(mpz_sizeinbase(v.get_num_mpz_t(), 2)) - long(mpz_sizeinbase(v.get_den_mpz_t(), 2));
}

/// Second stage, for elements too small or too thin for doubles: integers at
/// `bits` bits relative to the element's size with an a-priori error bound,
/// and no gcd anywhere (the exact path's cost is the canonicalisation of
/// fractions of hundreds of digits). In units of 2^-k (coordinates) and 2^-j
/// (weights):
///   DX_q = floor(x_q 2^k) - floor(x_0 2^k),  |x_q - x_0| 2^k in (DX_q - 1, DX_q + 1);
///   W_q = floor(w_q 2^j),                     w_q 2^j in [W_q, W_q + 1);
///   HX_q = W_q DX_q (exact integers), so |w_q (x_q - x_0) 2^(j+k) - HX_q| < Bw + Bx + 1 =: ex
/// with Bw = max W_q, Bx = max |DX_q|, |DY_q| (likewise HY_q; HW_q = W_q with
/// error < 1 =: ew). Each of the six products of a det3 has one entry of each
/// row; with |HX|, |HY| <= Ax = Bw Bx and |HW| <= Aw = Bw its error is below
/// delta = (Ax + ex)^2 (Aw + ew) - Ax^2 Aw (monotone in the entry bounds).
/// So S_g = sum M(a)M(b)M(e) det3(HX, HY, HW) differs from the exact
/// E_g M(g) / n^2 2^(2k+3j) by less than T_g = 6 delta sum_{triples of g} M.
FilterOutcome rational_coefficients_fixed_point(const Tables& T, const RationalTables& R, const Vec2<Rational>* p,
                                                const Rational* w, long bits) {
  FilterOutcome out;
  if (!R.fits) return out;
  const std::size_t Nn = T.sn.idx.size(), N1 = T.s1.idx.size();
  // Coordinate scale: from the largest coordinate (coarse), refined on the
  // differences (an element far below the coordinates' size needs more steps).
  long emax = std::numeric_limits<long>::min();
  for (std::size_t q = 0; q < Nn; ++q)
    for (const Rational* v : {&p[q].x, &p[q].y})
      if (sgn(*v) != 0) emax = std::max(emax, log2_estimate(*v) + 1);
  if (emax == std::numeric_limits<long>::min()) return out;  // every point at the origin: degenerate
  long wmax = std::numeric_limits<long>::min();
  for (std::size_t q = 0; q < Nn; ++q) wmax = std::max(wmax, log2_estimate(w[q]) + 1);  // w > 0 (checked)
  const long j = bits - wmax;
  thread_local std::vector<mpz_class> X, Y, HX, HY, HW, S;
  X.resize(Nn); Y.resize(Nn); HX.resize(Nn); HY.resize(Nn); HW.resize(Nn);
  long k = bits - emax;
  mpz_class bx;
  for (int round = 0;; ++round) {
    for (std::size_t q = 0; q < Nn; ++q) {
      floor_scaled(X[q], p[q].x, k);
      floor_scaled(Y[q], p[q].y, k);
    }
    for (std::size_t q = Nn; q-- > 0;) {
      X[q] -= X[0];
      Y[q] -= Y[0];
    }
    long dbits = 0;
    for (std::size_t q = 1; q < Nn; ++q)
      for (const mpz_class* d : {&X[q], &Y[q]})
        if (sgn(*d) != 0) dbits = std::max(dbits, long(mpz_sizeinbase(d->get_mpz_t(), 2)));
    if (dbits >= bits - 1) break;
    if (round == 4) return out;  // (numerically) a point
    k += bits - dbits;
  }
  mpz_class bw(0);
  bx = 0;
  for (std::size_t q = 0; q < Nn; ++q) {
    floor_scaled(HW[q], w[q], j);
    if (HW[q] > bw) bw = HW[q];
    for (const mpz_class* d : {&X[q], &Y[q]})
      if (mpz_cmpabs(d->get_mpz_t(), bx.get_mpz_t()) > 0) bx = abs(*d);
    HX[q] = HW[q] * X[q];
    HY[q] = HW[q] * Y[q];
  }
  const mpz_class ax = bw * bx, aw = bw, ex = bw + bx + 1, ew = 1;
  const mpz_class delta = (ax + ex) * (ax + ex) * (aw + ew) - ax * ax * aw;
  S.assign(T.sr.idx.size(), mpz_class(0));
  mpz_class m01, m02, m12, det;
  for (std::size_t a = 0; a < N1; ++a) {
    const std::uint32_t A = T.up[a][0];
    for (std::size_t b = 0; b < N1; ++b) {
      const std::uint32_t B = T.up[b][1];
      mpz_mul(m01.get_mpz_t(), HX[A].get_mpz_t(), HY[B].get_mpz_t());
      mpz_submul(m01.get_mpz_t(), HY[A].get_mpz_t(), HX[B].get_mpz_t());
      mpz_mul(m02.get_mpz_t(), HX[A].get_mpz_t(), HW[B].get_mpz_t());
      mpz_submul(m02.get_mpz_t(), HW[A].get_mpz_t(), HX[B].get_mpz_t());
      mpz_mul(m12.get_mpz_t(), HY[A].get_mpz_t(), HW[B].get_mpz_t());
      mpz_submul(m12.get_mpz_t(), HW[A].get_mpz_t(), HY[B].get_mpz_t());
      const mpz_class& wab = T.pair_w[a * N1 + b];
      m01 *= wab;
      m02 *= wab;
      m12 *= wab;
      const std::uint32_t* g = &R.gg[std::size_t(T.pair_g[a * N1 + b]) * N1];
      for (std::size_t e = 0; e < N1; ++e) {
        const std::uint32_t C = T.up[e][2];
        mpz_mul(det.get_mpz_t(), HW[C].get_mpz_t(), m01.get_mpz_t());
        mpz_submul(det.get_mpz_t(), HY[C].get_mpz_t(), m02.get_mpz_t());
        mpz_addmul(det.get_mpz_t(), HX[C].get_mpz_t(), m12.get_mpz_t());
        mpz_addmul_ui(S[g[e]].get_mpz_t(), det.get_mpz_t(), R.m1[e]);
      }
    }
  }
  const mpz_class six_delta = 6 * delta;
  auto threshold = [&](std::size_t g) { return mpz_class(six_delta * R.g_weight_sum[g]); };
  auto lower_bound = [&] {
    // E_g >= scale_g (S_g - T_g) / 2^(2k+3j).
    double lb = std::numeric_limits<double>::infinity();
    const long e2 = 2 * k + 3 * j;
    for (std::size_t g = 0; g < S.size(); ++g) {
      Rational v(mpz_class(S[g] - threshold(g)));
      if (e2 >= 0) mpq_div_2exp(v.get_mpq_t(), v.get_mpq_t(), mp_bitcnt_t(e2));
      else mpq_mul_2exp(v.get_mpq_t(), v.get_mpq_t(), mp_bitcnt_t(-e2));
      v *= R.scale[g];
      lb = std::min(lb, enclose(v).inf());
    }
    return lb;
  };
  bool all_positive = true;
  for (std::size_t g = 0; g < S.size() && all_positive; ++g) all_positive = S[g] > threshold(g);
  if (all_positive) return {+1, lower_bound()};
  const int m = T.sr.d;
  for (const std::size_t g : {T.sr.at(m, 0), T.sr.at(0, m), T.sr.at(0, 0)})
    if (mpz_class(-S[g]) > threshold(g)) return {-1, lower_bound()};
  return out;
}

// --- exact adaptive subdivision -------------------------------------------

/// A sub-triangle's coefficient net and its vertices (barycentric points of
/// the element) in the order of the net's corners (m,0,0), (0,m,0), (0,0,m).
struct Leaf {
  std::vector<Rational> c;
  Rational min;
  std::array<std::array<Rational, 3>, 3> v;
};

struct LeafOrder {
  bool operator()(const std::shared_ptr<Leaf>& a, const std::shared_ptr<Leaf>& b) const { return a->min > b->min; }
};

Rational min_of(const std::vector<Rational>& c) { return *std::min_element(c.begin(), c.end()); }

/// Bisects the net over (A, B, C) at P = (B + C) / 2. Children are returned
/// with P as their first vertex, (P, A, B) and (P, C, A), so that the next
/// bisection again splits the edge opposite the first (newest) vertex:
/// newest-vertex bisection keeps the sub-triangles in finitely many shapes.
/// Child coefficients are blossom values: (P,A,B)[i,j,k] = b^i_{j,k,0} and
/// (P,C,A)[i,j,k] = b^i_{k,0,j}, where b^r is the r-th de Casteljau level at P.
void bisect(const std::vector<Rational>& c, int m, std::vector<Rational>& c1, std::vector<Rational>& c2) {
  // levels[r] has degree m - r.
  std::vector<std::vector<Rational>> lv(m + 1);
  lv[0] = c;
  for (int r = 1; r <= m; ++r) {
    const int d = m - r;
    lv[r].resize(triangle_point_count(d));
    for (int i = d; i >= 0; --i)
      for (int j = d - i; j >= 0; --j) {
        Rational& out = lv[r][bernstein_index(d, i, j)];
        out = lv[r - 1][bernstein_index(d + 1, i, j + 1)] + lv[r - 1][bernstein_index(d + 1, i, j)];
        mpq_div_2exp(out.get_mpq_t(), out.get_mpq_t(), 1);
      }
  }
  c1.resize(c.size());
  c2.resize(c.size());
  for (int i = m; i >= 0; --i)
    for (int j = m - i; j >= 0; --j) {
      const int k = m - i - j, d = m - i;  // level i has degree d = j + k
      c1[bernstein_index(m, i, j)] = lv[i][bernstein_index(d, j, k)];
      c2[bernstein_index(m, i, j)] = lv[i][bernstein_index(d, k, 0)];
    }
}

bool corner_nonpositive(const std::vector<Rational>& c, int m) {
  return sgn(c[bernstein_index(m, m, 0)]) <= 0 || sgn(c[bernstein_index(m, 0, m)]) <= 0 ||
         sgn(c[bernstein_index(m, 0, 0)]) <= 0;
}

/// Records the smallest corner value of a leaf (known to be <= 0) as the witness.
void set_witness(const Leaf& leaf, int m, ElementBound& r) {
  const std::size_t at[3] = {bernstein_index(m, m, 0), bernstein_index(m, 0, m), bernstein_index(m, 0, 0)};
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (leaf.c[at[k]] < leaf.c[at[best]]) best = k;
  r.has_witness = true;
  r.witness = leaf.v[std::size_t(best)];
  r.witness_value = leaf.c[at[best]];
}

/// Vertices of the children of bisect(): P = (B + C) / 2, (P, A, B) and (P, C, A).
void bisect_vertices(const Leaf& leaf, Leaf& a, Leaf& b) {
  std::array<Rational, 3> p;
  for (int k = 0; k < 3; ++k) {
    p[k] = leaf.v[1][k] + leaf.v[2][k];
    mpq_div_2exp(p[k].get_mpq_t(), p[k].get_mpq_t(), 1);
  }
  a.v = {p, leaf.v[0], leaf.v[1]};
  b.v = {p, leaf.v[2], leaf.v[0]};
}

}  // namespace

double round_down(const Rational& q) { return enclose(q).inf(); }

ElementBound bound_from_coefficients(std::vector<Rational> coeffs, int m, const JacobianBoundOptions& opt,
                                     std::size_t* subdivisions_out) {
  ElementBound r;
  r.exact = true;
  auto root = std::make_shared<Leaf>();
  root->c = std::move(coeffs);
  root->min = min_of(root->c);
  root->v = {std::array<Rational, 3>{1, 0, 0}, std::array<Rational, 3>{0, 1, 0}, std::array<Rational, 3>{0, 0, 1}};
  if (sgn(root->min) > 0) {
    r.status = ElementStatus::certified_regular;
    r.lower_bound = round_down(root->min);
    return r;
  }
  if (corner_nonpositive(root->c, m) || m == 0) {
    r.status = ElementStatus::certified_irregular;
    r.lower_bound = round_down(root->min);
    set_witness(*root, m, r);
    return r;
  }
  // Leaves with a non-positive coefficient, smallest minimum first (refining
  // where the bound is worst finds a negative corner soonest and raises the bound).
  std::priority_queue<std::shared_ptr<Leaf>, std::vector<std::shared_ptr<Leaf>>, LeafOrder> open;
  open.push(root);
  Rational done_min;  // minimum over leaves already certified positive
  bool have_done = false;
  std::size_t splits = 0;
  while (!open.empty()) {
    if (splits >= opt.max_subdivisions) break;
    auto leaf = open.top();
    open.pop();
    auto a = std::make_shared<Leaf>(), b = std::make_shared<Leaf>();
    bisect(leaf->c, m, a->c, b->c);
    bisect_vertices(*leaf, *a, *b);
    ++splits;
    for (auto& ch : {a, b}) {
      ch->min = min_of(ch->c);
      if (sgn(ch->min) > 0) {
        if (!have_done || ch->min < done_min) done_min = ch->min;
        have_done = true;
      } else if (corner_nonpositive(ch->c, m)) {
        r.status = ElementStatus::certified_irregular;
        set_witness(*ch, m, r);
        Rational lb = ch->min;
        if (!open.empty() && open.top()->min < lb) lb = open.top()->min;
        if (leaf->min < lb) lb = leaf->min;
        r.lower_bound = round_down(lb);
        r.subdivisions = splits;
        if (subdivisions_out) *subdivisions_out = splits;
        return r;
      } else {
        open.push(ch);
      }
    }
  }
  r.subdivisions = splits;
  if (subdivisions_out) *subdivisions_out = splits;
  if (open.empty()) {
    r.status = ElementStatus::certified_regular;
    r.lower_bound = round_down(done_min);
  } else {
    r.status = ElementStatus::undecided;
    Rational lb = open.top()->min;
    if (have_done && done_min < lb) lb = done_min;
    r.lower_bound = round_down(lb);
  }
  return r;
}

std::vector<Rational> det_coefficients(int n, const Vec2<Rational>* p, const Rational* w) {
  const Tables& T = tables(n);
  if (!w) return poly_coefficients(T, p);
  return rational_coefficients(T, p, w);
}

std::vector<Rational> det_coefficients(const Mesh<Rational>& mesh, std::size_t t) {
  const std::size_t per = mesh.points_per_triangle();
  return det_coefficients(mesh.degree, mesh.control_points.data() + t * per,
                          mesh.weights.empty() ? nullptr : mesh.weights.data() + t * per);
}

int jacobian_filter(int n, const Enclosure* x, const Enclosure* y, const Enclosure* w, double* lower_bound) {
  const Tables& T = tables(n);
  const std::size_t Nn = T.sn.idx.size();
  thread_local std::vector<I> px, py, pw;
  px.resize(Nn); py.resize(Nn);
  for (std::size_t q = 0; q < Nn; ++q) {
    if (!(x[q].lo <= x[q].hi) || !(y[q].lo <= y[q].hi)) return 0;  // NaN or an empty enclosure
    px[q] = I(x[q].lo, x[q].hi);
    py[q] = I(y[q].lo, y[q].hi);
  }
  CGAL::Protect_FPU_rounding<true> guard;
  if (w) {
    pw.resize(Nn);
    for (std::size_t q = 0; q < Nn; ++q) {
      if (!(w[q].lo <= w[q].hi) || !(w[q].lo > 0)) return 0;  // the exact path decides non-positive weights
      pw[q] = I(w[q].lo, w[q].hi);
    }
    const FilterOutcome f = rational_coefficients_filtered(T, rational_tables(n), px.data(), py.data(), pw.data());
    if (f.sign != 0 && lower_bound) *lower_bound = f.lb;
    return f.sign;
  }
  thread_local std::vector<I> c;
  if (!poly_coefficients_filtered(T, px.data(), py.data(), c)) return 0;
  double lb = std::numeric_limits<double>::infinity();
  for (const I& v : c) {
    if (!(v.inf() > 0)) {
      // A corner coefficient is the value of det J at that corner.
      const int m = T.sm.d;
      for (const std::size_t g : {T.sm.at(m, 0), T.sm.at(0, m), T.sm.at(0, 0)})
        if (c[g].sup() < 0) return -1;
      return 0;
    }
    lb = std::min(lb, v.inf());
  }
  if (lower_bound) *lower_bound = lb;
  return +1;
}

ElementBound jacobian_bound(const Mesh<Rational>& mesh, std::size_t t, const JacobianBoundOptions& opt,
                            JacobianStats* stats) {
  const std::size_t per = mesh.points_per_triangle();
  return jacobian_bound(mesh.degree, mesh.control_points.data() + t * per,
                        mesh.weights.empty() ? nullptr : mesh.weights.data() + t * per, opt, stats);
}

ElementBound jacobian_bound(int n, const Vec2<Rational>* p, const Rational* weights, const JacobianBoundOptions& opt,
                            JacobianStats* stats) {
  const bool rational = weights != nullptr;
  const std::size_t per = triangle_point_count(n);
  if (rational) {
    // RBG 2022, Def. 2 and Sec. 4: the homogeneous construction needs positive
    // weights (W > 0 on the triangle, so sign det J = sign E). A weight <= 0 is
    // rejected outright: the map may have a pole or change orientation.
    for (std::size_t q = 0; q < per; ++q)
      if (sgn(weights[q]) <= 0) {
        ElementBound r;
        r.status = ElementStatus::certified_irregular;
        r.nonpositive_weight = true;
        r.exact = true;
        r.lower_bound = -std::numeric_limits<double>::infinity();
        return r;
      }
  }
  const Tables& T = tables(n);
  if (opt.use_filter && rational) {
    // Rational: double intervals, then integers at 128 and 512 bits relative
    // to the element (no gcd), then the exact coefficients. A filter stage
    // decides "regular" (every coefficient certainly > 0) or "irregular" (a
    // corner coefficient certainly < 0: det J < 0 at that corner).
    const RationalTables& R = rational_tables(n);
    const Rational* w = weights;
    if (stats) ++stats->filter_calls;
    FilterOutcome f;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      f = rational_coefficients_filtered(T, R, p, w);
    }
    if (f.sign != 0) {
      if (stats) ++stats->filter_certified;
    } else {
      for (const long bits : {128L, 512L}) {
        f = rational_coefficients_fixed_point(T, R, p, w, bits);
        if (f.sign != 0) {
          if (stats) ++stats->fixed_point_certified;
          break;
        }
      }
    }
    if (f.sign != 0) {
      ElementBound r;
      r.status = f.sign > 0 ? ElementStatus::certified_regular : ElementStatus::certified_irregular;
      r.lower_bound = f.lb;
      return r;
    }
  }
  if (opt.use_filter && !rational) {
    if (stats) ++stats->filter_calls;
    thread_local std::vector<I> c;
    bool ok;
    double lb = std::numeric_limits<double>::infinity();
    bool all_positive = true;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      ok = poly_coefficients_filtered(T, p, c);
      if (ok)
        for (const I& x : c) {
          if (!(x.inf() > 0)) { all_positive = false; break; }
          lb = std::min(lb, x.inf());
        }
    }
    if (ok && all_positive) {
      if (stats) ++stats->filter_certified;
      ElementBound r;
      r.status = ElementStatus::certified_regular;
      r.lower_bound = lb;
      return r;
    }
  }
  if (opt.use_filter && !rational) {
    // Second stage: fixed point relative to the element's size, 128 then
    // 512 bits (enough for the slivers of a 1e-30 degree corner).
    for (const long bits : {128L, 512L}) {
      double lb = 0;
      const int sign = poly_coefficients_fixed_point(T, p, bits, &lb);
      if (sign > 0) {
        if (stats) ++stats->fixed_point_certified;
        ElementBound r;
        r.status = ElementStatus::certified_regular;
        r.lower_bound = lb;
        return r;
      }
      if (sign < 0) break;  // a negative corner: let the exact path say so, with its bound
    }
  }
  if (stats) ++stats->exact_fallbacks;
  std::size_t subs = 0;
  ElementBound r = bound_from_coefficients(det_coefficients(n, p, weights), det_degree(n, rational), opt, &subs);
  if (stats) stats->subdivisions += subs;
  return r;
}

Rational evaluate_bernstein(const std::vector<Rational>& coeffs, int m, const Rational& la, const Rational& lb,
                            const Rational& lc) {
  std::vector<Rational> cur = coeffs, next;
  for (int d = m; d > 0; --d) {
    next.assign(triangle_point_count(d - 1), Rational(0));
    for (int i = d - 1; i >= 0; --i)
      for (int j = d - 1 - i; j >= 0; --j)
        next[bernstein_index(d - 1, i, j)] = la * cur[bernstein_index(d, i + 1, j)] +
                                             lb * cur[bernstein_index(d, i, j + 1)] +
                                             lc * cur[bernstein_index(d, i, j)];
    cur.swap(next);
  }
  return cur[0];
}

Rational integral_of_bernstein(const std::vector<Rational>& coeffs, int m) {
  Rational s;
  for (const auto& c : coeffs) s += c;
  return s / Rational((m + 1) * (m + 2));
}

}  // namespace bguard::verify
