#include "core/loop_area.hpp"

#include <algorithm>

namespace bguard {

Rational integral_x_dy(const std::vector<Vec2<Rational>>& c) {
  // x(t) y'(t) = sum_i sum_j x_i n dy_j B^n_i B^{n-1}_j and
  // B^n_i B^{n-1}_j = C(n,i) C(n-1,j) / C(2n-1,i+j) B^{2n-1}_{i+j}, whose
  // integral is 1/(2n): weight C(n,i) C(n-1,j) / (2 C(2n-1, i+j)).
  const int n = int(c.size()) - 1;
  Rational s;
  for (int j = 0; j < n; ++j) {
    const Rational dy = c[j + 1].y - c[j].y;
    if (sgn(dy) == 0) continue;
    Rational inner;
    for (int i = 0; i <= n; ++i)
      if (sgn(c[i].x) != 0) inner += c[i].x * binomial(n, i) / binomial(2 * n - 1, i + j);
    s += inner * binomial(n - 1, j) * dy;
  }
  return s / 2;
}

bool positive_weights(const std::vector<Rational>& w) {
  return std::all_of(w.begin(), w.end(), [](const Rational& x) { return sgn(x) > 0; });
}

bool geometric_weights(const std::vector<Rational>& w) {
  if (!positive_weights(w)) return false;
  for (std::size_t i = 1; i + 1 < w.size(); ++i)
    if (w[i] * w[i] != w[i - 1] * w[i + 1]) return false;
  return true;
}


namespace {

/// One rational piece of a boundary loop in the area enclosure below.
struct AreaPiece {
  HomogeneousCurve h;
  Rational chord;       ///< integral of x dy along the chord P_0 -> P_n
  Rational bound;       ///< |integral of x dy along the piece - chord| <= bound
  bool bounded = true;  ///< false when the chord is degenerate (P_0 = P_n, not a point)
};

/// The signed area A of the closed path "piece, then its chord back" is
/// invariant under rigid motions; in coordinates s along the chord D = P_n - P_0
/// and d across it (both scaled by |D|), A = -integral of d ds over the piece
/// (d = 0 on the chord). With positive weights the piece lies in the convex
/// hull of its control points, so |d| <= max_i |cross(D, P_i - P_0)| / |D|, and
/// (variation diminishing: a line s = const meets the piece no more often than
/// the control polygon) the total variation of s is at most
/// sum_i |dot(D, P_{i+1} - P_i)| / |D|. Hence |A| <= max|cross| * sum|dot| / |D|^2,
/// a rational bound that shrinks like h^3 under subdivision.
AreaPiece area_piece(HomogeneousCurve h) {
  AreaPiece a;
  const Poly<Rational> p = euclidean_points(h);
  const Vec2<Rational>& p0 = p.front();
  const Vec2<Rational>& pn = p.back();
  a.chord = (p0.x + pn.x) * (pn.y - p0.y) / 2;
  const Vec2<Rational> D = pn - p0;
  const Rational dd = dot(D, D);
  if (sgn(dd) == 0) {
    a.bounded = std::all_of(p.begin(), p.end(), [&](const Vec2<Rational>& x) { return x == p0; });  // a point: A = 0
  } else {
    Rational maxd, tv;
    for (std::size_t i = 0; i < p.size(); ++i) {
      maxd = std::max(maxd, Rational(abs(cross(D, p[i] - p0))));
      if (i + 1 < p.size()) tv += abs(dot(D, p[i + 1] - p[i]));
    }
    a.bound = maxd * tv / dd;
  }
  a.h = std::move(h);
  return a;
}

bool box_excludes(const Poly<Rational>& p, const Vec2<Rational>& q) {
  bool lx = true, gx = true, ly = true, gy = true;
  for (const auto& v : p) {
    lx = lx && q.x < v.x;
    gx = gx && q.x > v.x;
    ly = ly && q.y < v.y;
    gy = gy && q.y > v.y;
  }
  return lx || gx || ly || gy;
}

/// Appends the control polygon (without its last point) of sub-curves of h
/// whose boxes exclude q; false past max_depth.
bool homotopic_polygon(const HomogeneousCurve& h, const Vec2<Rational>& q, int depth, int max_depth,
                       std::vector<Vec2<Rational>>& out) {
  const Poly<Rational> p = euclidean_points(h);
  if (box_excludes(p, q)) {
    out.insert(out.end(), p.begin(), p.end() - 1);  // the last point starts the next piece
    return true;
  }
  if (depth >= max_depth) return false;
  auto [l, r] = bisect(h);
  return homotopic_polygon(l, q, depth + 1, max_depth, out) && homotopic_polygon(r, q, depth + 1, max_depth, out);
}

}  // namespace

std::optional<int> area_sign(const Rational& exact, std::vector<HomogeneousCurve> pieces, std::size_t max_pieces) {
  std::vector<AreaPiece> cur;
  cur.reserve(pieces.size());
  for (auto& h : pieces) cur.push_back(area_piece(std::move(h)));
  for (;;) {
    Rational total = exact, err;
    bool bounded = true;
    for (const AreaPiece& a : cur) {
      total += a.chord;
      if (a.bounded) err += a.bound;
      else bounded = false;
    }
    if (bounded && (abs(total) > err || sgn(err) == 0)) return sgn(total);
    // Bisect the unbounded pieces and those at or above the mean bound.
    const Rational mean = cur.empty() ? Rational(0) : err / Rational(static_cast<long>(cur.size()));
    std::vector<AreaPiece> next;
    for (AreaPiece& a : cur) {
      if (!a.bounded || (sgn(a.bound) > 0 && a.bound >= mean)) {
        auto [l, r] = bisect(a.h);
        next.push_back(area_piece(std::move(l)));
        next.push_back(area_piece(std::move(r)));
      } else {
        next.push_back(std::move(a));
      }
      if (next.size() > max_pieces) return std::nullopt;
    }
    cur = std::move(next);
  }
}


std::optional<int> winding_number(const Vec2<Rational>& q, const std::vector<HomogeneousCurve>& chain, int max_depth) {
  std::vector<Vec2<Rational>> poly;
  for (const auto& h : chain)
    if (!homotopic_polygon(h, q, 0, max_depth, poly)) return std::nullopt;
  int w = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    // Only edges crossing the line y = q.y matter; the orientation (two
    // rational products) is computed for those alone.
    const bool up = a.y <= q.y && b.y > q.y, down = b.y <= q.y && a.y > q.y;
    if (!up && !down) continue;
    const int o = sgn(Rational((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)));
    if (up && o > 0) ++w;
    else if (down && o < 0) --w;
  }
  return w;
}

}  // namespace bguard
