#include "backends/triangulate_domain.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/mpq_class.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <list>
#include <optional>
#include <set>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/short_choices.hpp"

namespace bguard {

namespace {

// The float backend triangulates its double points with exact predicates
// (Epick); the exact backend hands CGAL its rationals (Epeck, lazy exact with
// interval filtering). No coordinate is ever read back from CGAL: vertices
// carry our point ids.
template <class B> struct KernelOf;
template <> struct KernelOf<FloatBackend> {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  static K::Point_2 point(const Vec2<double>& p) { return {p.x, p.y}; }
};
template <> struct KernelOf<ExactBackend> {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  // A coordinate that is exactly a double (all but the rectangle's corners
  // after the short choices, issue 10) enters as that double: CGAL's lazy
  // number keeps it as its own point interval and builds the exact value
  // only if a predicate needs it. Through a GMP rational, the conversion was
  // a third of the exact step 3 on D 1,000 (callgrind). Same values, so the
  // same (exact) predicates and the same triangulation.
  static K::FT ft(const InlineRational& q) {
    if (double d; q.exact_double(d)) return K::FT(d);
    return K::FT(K::FT::ET(q.rational()));
  }
  static K::Point_2 point(const Vec2<ExactBackend::FT>& p) { return {ft(p.x), ft(p.y)}; }
};

struct FaceInfo {
  int depth = -1;
  std::size_t stamp = 0;  ///< refinement: the conflict region being collected
};

using QP = Vec2<Rational>;

// Every decision of the refinement is the sign of a polynomial in the
// points' exact coordinates: evaluated in interval arithmetic first (CGAL's
// Interval_nt, rounding protected) and in rationals only when the interval
// contains 0 -- Fig. 19's corner points are rationals of thousands of bits.
using I = CGAL::Interval_nt<>;
using IP = Vec2<I>;
IP ival(const QP& p) { return {I(CGAL::to_interval(p.x)), I(CGAL::to_interval(p.y))}; }

template <class T> T orient_e(const Vec2<T>& a, const Vec2<T>& b, const Vec2<T>& c) {
  return T((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}
template <class T> T sq_e(const Vec2<T>& a, const Vec2<T>& b) {
  const T dx = b.x - a.x, dy = b.y - a.y;
  return T(dx * dx + dy * dy);
}
template <class T> T incircle_e(const Vec2<T>& a, const Vec2<T>& b, const Vec2<T>& c, const Vec2<T>& p) {
  const T ax = a.x - p.x, ay = a.y - p.y, bx = b.x - p.x, by = b.y - p.y, cx = c.x - p.x, cy = c.y - p.y;
  return T((ax * ax + ay * ay) * (bx * cy - by * cx) - (bx * bx + by * by) * (ax * cy - ay * cx) +
           (cx * cx + cy * cy) * (ax * by - ay * bx));
}
/// The sign of v, or 0 with *certain = false when the interval straddles 0.
int interval_sign(const I& v, bool* certain) {
  *certain = true;
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  *certain = false;
  return 0;
}
int orient_sign(const QP& a, const QP& b, const QP& c) {
  bool ok;
  const int s = interval_sign(orient_e(ival(a), ival(b), ival(c)), &ok);
  return ok ? s : sgn(orient_e(a, b, c));
}
Rational sq(const QP& a, const QP& b) { return sq_e(a, b); }
/// p strictly inside the circle through the counter-clockwise a, b, c.
bool in_circle(const QP& a, const QP& b, const QP& c, const QP& p) {
  bool ok;
  const int s = interval_sign(incircle_e(ival(a), ival(b), ival(c), ival(p)), &ok);
  return (ok ? s : sgn(incircle_e(a, b, c, p))) > 0;
}

/// The CDT of the points and constraints (vertices carry the point ids), the
/// nesting depths of its faces, and the steps both entry points share.
template <Backend B>
struct DomainCdt {
  using K = typename KernelOf<B>::K;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, K>;
  using Fb0 = CGAL::Constrained_triangulation_face_base_2<K>;
  using Fb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K, Fb0>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
  using FH = typename CDT::Face_handle;
  using VH = typename CDT::Vertex_handle;

  CDT cdt;
  std::vector<VH> handle;

  /// Empty on success, else the reason.
  std::string build(const std::vector<Vec2<typename B::FT>>& points,
                    const std::vector<std::pair<std::size_t, std::size_t>>& constraints) {
    std::vector<std::pair<typename K::Point_2, std::size_t>> input;
    input.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) input.emplace_back(KernelOf<B>::point(points[i]), i);
    cdt.insert(input.begin(), input.end());
    if (cdt.number_of_vertices() != points.size()) return "duplicate points in the triangulation input";
    handle.resize(points.size());
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) handle[v->info()] = v;
    try {
      for (const auto& [a, b] : constraints) cdt.insert_constraint(handle[a], handle[b]);
    } catch (const typename CDT::Intersection_of_constraints_exception&) {
      return "two envelope edges cross (an envelope conflict survived step 2)";
    }
    if (cdt.number_of_vertices() != points.size()) return "constraint intersections created new vertices";
    return check_edges(constraints, constraints.size());
  }

  /// The first `count` constraints are edges of the triangulation.
  std::string check_edges(const std::vector<std::pair<std::size_t, std::size_t>>& constraints, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) {
      FH f;
      int idx;
      if (!cdt.is_edge(handle[constraints[k].first], handle[constraints[k].second], f, idx))
        return "a point lies on an envelope edge and splits it (degenerate envelopes)";
    }
    return {};
  }

  /// Nesting depth by flood fill across constrained edges (parity of crossings).
  void flood() {
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().depth = -1;
    std::list<FH> frontier{cdt.infinite_face()};
    cdt.infinite_face()->info().depth = 0;
    std::list<FH> next_level;
    int level = 0;
    while (!frontier.empty()) {
      while (!frontier.empty()) {
        auto f = frontier.front();
        frontier.pop_front();
        for (int i = 0; i < 3; ++i) {
          auto n = f->neighbor(i);
          if (n->info().depth != -1) continue;
          if (cdt.is_constrained(typename CDT::Edge(f, i))) {
            next_level.push_back(n);
          } else {
            n->info().depth = level;
            frontier.push_back(n);
          }
        }
      }
      ++level;
      for (auto f : next_level)
        if (f->info().depth == -1) {
          f->info().depth = level;
          frontier.push_back(f);
        }
      next_level.clear();
    }
  }

  void collect(DomainTriangulation& out) const {
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
      if (f->info().depth % 2 == 1)
        out.faces.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
};

/// Ruppert's refinement with protected guard edges (Step3Refinement).
template <Backend B>
class Refiner {
  using D = DomainCdt<B>;
  using FH = typename D::FH;
  using VH = typename D::VH;
  using Edge = typename D::CDT::Edge;
  using FT = typename B::FT;
  using Key = std::array<std::size_t, 3>;

 public:
  Refiner(D& d, std::vector<Vec2<FT>>& points, const std::vector<std::pair<std::size_t, std::size_t>>& constraints,
          const Step3Refinement& crit, RefinementCounts& counts)
      : d_(d), points_(points), crit_(crit), counts_(counts) {
    q_.reserve(points.size());
    for (const auto& p : points) q_.push_back(exact(p));
    for (std::size_t k = 0; k < crit.guard_constraints && k < constraints.size(); ++k)
      guard_.insert(key(constraints[k].first, constraints[k].second));
  }

  /// Empty on success.
  std::string run() {
    for (auto f = d_.cdt.finite_faces_begin(); f != d_.cdt.finite_faces_end(); ++f) consider(f);
    while (!queue_.empty()) {
      const std::array<VH, 3> t = queue_.front();
      queue_.pop_front();
      FH f;
      if (!d_.cdt.is_face(t[0], t[1], t[2], f)) continue;  // destroyed since it was queued
      const Key k = sorted(f);
      if (refused_.count(k)) continue;
      if (counts_.steiner_points + counts_.rectangle_splits >= crit_.max_points)
        return "step 3 refinement would insert more than " + std::to_string(crit_.max_points) +
               " points without meeting its criteria";
      refine(f, k);
    }
    return {};
  }

  bool bad(const QP& a, const QP& b, const QP& c, std::size_t ia, std::size_t ib, std::size_t ic) const {
    // A triangle touching two guarding triangles is refined as well: Sec.
    // 3.4 (3) would split it at an interior point (smallest angles below any
    // criterion), its circumcentre usually separates them with good angles.
    if (!in_regions(a, b, c)) return false;
    const int g = int(guard_.count(key(ia, ib))) + int(guard_.count(key(ib, ic))) + int(guard_.count(key(ic, ia)));
    return g >= 2 || refinement_bad_shape(a, b, c, crit_);
  }

  /// The triangle's bounding box meets a box of crit_.regions (or there are none); exact.
  bool in_regions(const QP& a, const QP& b, const QP& c) const {
    if (crit_.regions.empty()) return true;
    const ExactBox t = exact_box(a, b, c);
    for (const ExactBox& r : crit_.regions)
      if (boxes_meet(t, r)) return true;
    return false;
  }

 private:
  static std::pair<std::size_t, std::size_t> key(std::size_t a, std::size_t b) { return {std::min(a, b), std::max(a, b)}; }
  static QP exact(const Vec2<FT>& p) { return {B::to_rational(p.x), B::to_rational(p.y)}; }
  static Key sorted(FH f) {
    Key k{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::sort(k.begin(), k.end());
    return k;
  }
  const QP& pt(VH v) const { return q_[v->info()]; }

  void consider(FH f) {
    if (d_.cdt.is_infinite(f) || f->info().depth % 2 != 1) return;
    VH a = f->vertex(0), b = f->vertex(1), c = f->vertex(2);
    if (bad(pt(a), pt(b), pt(c), a->info(), b->info(), c->info())) queue_.push_back({a, b, c});
  }

  void refuse(const Key& k, std::size_t& counter) {
    refused_.insert(k);
    ++counter;
  }

  void refine(FH t, const Key& k) {
    const QP& a = pt(t->vertex(0));
    const QP& b = pt(t->vertex(1));
    const QP& c = pt(t->vertex(2));
    const QP cc = exact_circumcenter(a, b, c);
    const QP g{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3};
    // The conflict region of cc reachable from t without crossing a constraint.
    ++stamp_;
    std::vector<FH> zone{t};
    t->info().stamp = stamp_;
    std::vector<Edge> walls;
    for (std::size_t i = 0; i < zone.size(); ++i) {
      const FH f = zone[i];
      for (int e = 0; e < 3; ++e) {
        if (d_.cdt.is_constrained(Edge(f, e))) {
          walls.emplace_back(f, e);
          continue;
        }
        const FH n = f->neighbor(e);
        if (n->info().stamp == stamp_ || d_.cdt.is_infinite(n)) continue;
        if (in_circle(pt(n->vertex(0)), pt(n->vertex(1)), pt(n->vertex(2)), cc)) {
          n->info().stamp = stamp_;
          zone.push_back(n);
        }
      }
    }
    // Ruppert: a circumcentre encroaching a constraint (or lying behind it)
    // is not inserted; the constraint is split instead. Guard edges are never
    // split (BG Sec. 3.4 (3)-(4): a curved element's straight sides carry no
    // vertex), so then the triangle is kept.
    std::vector<std::pair<std::size_t, std::size_t>> split;  // by vertex ids: a split invalidates face handles
    for (const Edge& w : walls) {
      const VH p = w.first->vertex(D::CDT::cw(w.second)), q = w.first->vertex(D::CDT::ccw(w.second));
      if (!encroaches(cc, pt(p), pt(q)) && !segments_meet(g, cc, pt(p), pt(q))) continue;
      if (guard_.count(key(p->info(), q->info()))) return refuse(k, counts_.refused_guard);
      split.emplace_back(p->info(), q->info());
    }
    if (!split.empty()) {
      for (const auto& [p, q] : split) split_side(p, q);
      return requeue(k);  // t, if it survived the splits, is tried again
    }
    // The point to insert: the circumcentre (exact), its nearest double
    // (float), or a short dyadic point near it (exact, issue 10: any point
    // well inside the circumcircle keeps Ruppert's spacing argument).
    std::optional<QP> p;
    if constexpr (std::is_same_v<FT, double>) {
      const QP r{rational_from_double(nearest_double(cc.x)), rational_from_double(nearest_double(cc.y))};
      if (placeable(zone, a, b, c, r)) p = r;
    } else {
      if (crit_.short_points) {
        const double r2 = to_double(sq(a, cc));
        if (const auto grid = short_choice::grid_for(std::sqrt(r2) / 64)) {
          QP r = short_choice::round_dyadic(cc, *grid);
          if (short_choice::bits(r) < short_choice::bits(cc) && placeable(zone, a, b, c, r)) p = std::move(r);
        }
      }
      if (!p && placeable(zone, a, b, c, cc)) p = cc;
    }
    if (!p) {
      // cc itself is placeable when it lies in the zone; tell the two apart.
      bool reached = false;
      for (const FH f : zone) reached = reached || in_closed(f, cc);
      return refuse(k, reached ? counts_.refused_rounding : counts_.refused_unreached);
    }
    insert(*p, t, t->info().depth);
    ++counts_.steiner_points;
  }

  void requeue(const Key& k) {
    std::array<VH, 3> v{d_.handle[k[0]], d_.handle[k[1]], d_.handle[k[2]]};
    FH f;
    if (d_.cdt.is_face(v[0], v[1], v[2], f)) queue_.push_front({f->vertex(0), f->vertex(1), f->vertex(2)});
  }

  bool in_closed(FH f, const QP& p) const {
    const QP& a = pt(f->vertex(0));
    const QP& b = pt(f->vertex(1));
    const QP& c = pt(f->vertex(2));
    return orient_sign(a, b, p) >= 0 && orient_sign(b, c, p) >= 0 && orient_sign(c, a, p) >= 0;
  }

  /// p strictly inside t's circumcircle (so t is destroyed) and in a face
  /// of the zone, neither a vertex nor on a constrained edge (so inserting it
  /// splits no constraint and stays in the region).
  bool placeable(const std::vector<FH>& zone, const QP& a, const QP& b, const QP& c, const QP& p) const {
    if (!in_circle(a, b, c, p)) return false;
    for (const FH f : zone) {
      if (!in_closed(f, p)) continue;
      for (int e = 0; e < 3; ++e) {
        const QP& u = pt(f->vertex(D::CDT::cw(e)));
        const QP& v = pt(f->vertex(D::CDT::ccw(e)));
        if (orient_sign(u, v, p) == 0 && d_.cdt.is_constrained(Edge(f, e))) return false;
      }
      for (int i = 0; i < 3; ++i)
        if (pt(f->vertex(i)) == p) return false;
      return true;
    }
    return false;
  }

  Vec2<FT> backend_point(const QP& p) const {
    if constexpr (std::is_same_v<FT, double>) return {to_double(p.x), to_double(p.y)};  // exact: p is a double
    else return {FT(p.x), FT(p.y)};
  }

  void insert(const QP& p, FH hint, int depth) {
    const std::size_t before = d_.cdt.number_of_vertices();
    const VH v = d_.cdt.insert(KernelOf<B>::point(backend_point(p)), hint);
    if (d_.cdt.number_of_vertices() == before) return;  // not reached: p is no vertex (placeable, split_side)
    v->info() = points_.size();
    points_.push_back(backend_point(p));
    q_.push_back(p);
    d_.handle.push_back(v);
    auto fc = d_.cdt.incident_faces(v), end = fc;
    do fc->info().depth = d_.cdt.is_infinite(fc) ? 0 : depth;
    while (++fc != end);
    do consider(fc);
    while (++fc != end);
  }

  /// A rectangle side (axis-parallel, so the point between its ends lies on
  /// it exactly in doubles too) split between its ends.
  void split_side(std::size_t ip, std::size_t iq) {
    FH f;
    int i;
    if (!d_.cdt.is_edge(d_.handle[ip], d_.handle[iq], f, i)) return;
    if (d_.cdt.is_infinite(f)) f = f->neighbor(i);  // the side's face inside the rectangle
    const int depth = f->info().depth;
    const Vec2<FT> u = points_[ip], v = points_[iq];
    // Ruppert splits at the midpoint; any point of the middle half keeps his
    // spacing argument: exact, the simplest rational there (short, issue 10);
    // float, the midpoint's double.
    auto middle = [](const FT& lo, const FT& hi) -> FT {
      if constexpr (std::is_same_v<FT, double>) return B::between(lo, hi);
      else {
        const FT quarter = (hi - lo) / 4;
        return B::between(FT(lo + quarter), FT(hi - quarter));
      }
    };
    Vec2<FT> m = u;
    if (u.x == v.x) m.y = B::compare(u.y, v.y) < 0 ? middle(u.y, v.y) : middle(v.y, u.y);
    else m.x = B::compare(u.x, v.x) < 0 ? middle(u.x, v.x) : middle(v.x, u.x);
    if (m == u || m == v) return;  // float: adjacent doubles, nothing between
    // CGAL refuses a point on a constraint under No_constraint_intersection_tag:
    // the side (a hull edge, so nothing flips) is unconstrained, the point
    // inserted on it, and the two halves constrained again.
    d_.cdt.remove_constrained_edge(f, i);
    const VH nv = d_.cdt.insert(KernelOf<B>::point(m));
    d_.cdt.insert_constraint(d_.handle[ip], nv);
    d_.cdt.insert_constraint(nv, d_.handle[iq]);
    nv->info() = points_.size();
    points_.push_back(m);
    q_.push_back(exact(m));
    d_.handle.push_back(nv);
    ++counts_.rectangle_splits;
    auto fc = d_.cdt.incident_faces(nv), end = fc;
    do fc->info().depth = d_.cdt.is_infinite(fc) ? 0 : depth;
    while (++fc != end);
    do consider(fc);
    while (++fc != end);
  }

  D& d_;
  std::vector<Vec2<FT>>& points_;
  const Step3Refinement& crit_;
  RefinementCounts& counts_;
  std::vector<QP> q_;  ///< the points as exact rationals (every decision is made on these)
  std::set<std::pair<std::size_t, std::size_t>> guard_;
  std::set<Key> refused_;
  std::deque<std::array<VH, 3>> queue_;
  std::size_t stamp_ = 0;
};

}  // namespace

ExactBox exact_box(const QP& a, const QP& b, const QP& c) {
  return {QP{std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y})}, QP{std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y})}};
}

bool boxes_meet(const ExactBox& p, const ExactBox& q) {
  return !(p[1].x < q[0].x || q[1].x < p[0].x || p[1].y < q[0].y || q[1].y < p[0].y);
}

bool refinement_bad_shape(const QP& a, const QP& b, const QP& c, const Step3Refinement& crit) {
  const IP ia = ival(a), ib = ival(b), ic = ival(c);
  const I la = sq_e(ib, ic), lb = sq_e(ic, ia), lc = sq_e(ia, ib);  // opposite a, b, c
  bool ok;
  std::optional<Rational> ela, elb, elc;  // exact squared lengths, when an interval does not decide
  auto exact_len = [&](int k) -> const Rational& {
    auto& e = k == 0 ? ela : (k == 1 ? elb : elc);
    if (!e) e = k == 0 ? sq(b, c) : (k == 1 ? sq(c, a) : sq(a, b));
    return *e;
  };
  if (sgn(crit.max_edge2) > 0) {
    const I m(CGAL::to_interval(crit.max_edge2));
    const I l[3] = {la, lb, lc};
    for (int k = 0; k < 3; ++k) {
      const int s = interval_sign(l[k] - m, &ok);
      if (ok ? s > 0 : exact_len(k) > crit.max_edge2) return true;
    }
  }
  if (sgn(crit.min_sin2) <= 0) return false;
  // sin^2 of the angle at a vertex is cross^2 / (|u|^2 |v|^2) for its two
  // sides u, v. Some angle has sin^2 < s iff the smallest does: an angle
  // above 180 deg - alpha leaves less than alpha to the other two (alpha <= 30 deg).
  const I s(CGAL::to_interval(crit.min_sin2));
  const I cross = orient_e(ia, ib, ic), cross2 = cross * cross;
  std::optional<Rational> ecross2;
  const I sides[3] = {lb * lc, lc * la, la * lb};  // at a, b, c
  for (int k = 0; k < 3; ++k) {
    const int sg = interval_sign(cross2 - s * sides[k], &ok);
    if (ok) {
      if (sg < 0) return true;
      continue;
    }
    if (!ecross2) {
      const Rational x = orient_e(a, b, c);
      ecross2 = x * x;
    }
    const Rational es = k == 0 ? Rational(exact_len(1) * exact_len(2))
                               : (k == 1 ? Rational(exact_len(2) * exact_len(0)) : Rational(exact_len(0) * exact_len(1)));
    if (*ecross2 < crit.min_sin2 * es) return true;
  }
  return false;
}

QP exact_circumcenter(const QP& a, const QP& b, const QP& c) {
  const Rational bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const Rational d = 2 * (bx * cy - by * cx);
  const Rational b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  return {a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d};
}

bool segments_meet(const QP& g, const QP& c, const QP& p, const QP& q) {
  const int o1 = orient_sign(p, q, g), o2 = orient_sign(p, q, c), o3 = orient_sign(g, c, p), o4 = orient_sign(g, c, q);
  if (o1 * o2 > 0 || o3 * o4 > 0) return false;
  if (o1 == 0 && o2 == 0) {  // collinear: the projections overlap
    auto overlap = [](Rational a0, Rational a1, Rational b0, Rational b1) {
      if (a0 > a1) std::swap(a0, a1);
      if (b0 > b1) std::swap(b0, b1);
      return !(a1 < b0 || b1 < a0);
    };
    return overlap(g.x, c.x, p.x, q.x) && overlap(g.y, c.y, p.y, q.y);
  }
  return true;
}

bool encroaches(const QP& c, const QP& p, const QP& q) {
  const IP ic = ival(c), ip = ival(p), iq = ival(q);
  bool ok;
  const int s = interval_sign((ip.x - ic.x) * (iq.x - ic.x) + (ip.y - ic.y) * (iq.y - ic.y), &ok);
  return (ok ? s : sgn(Rational((p.x - c.x) * (q.x - c.x) + (p.y - c.y) * (q.y - c.y)))) <= 0;
}

template <Backend B>
DomainTriangulation triangulate_domain(const std::vector<Vec2<typename B::FT>>& points,
                                       const std::vector<std::pair<std::size_t, std::size_t>>& constraints) {
  DomainTriangulation out;
  DomainCdt<B> d;
  if (out.error = d.build(points, constraints); !out.error.empty()) return out;
  d.flood();
  d.collect(out);
  return out;
}

template <Backend B>
DomainTriangulation refine_domain(std::vector<Vec2<typename B::FT>>& points,
                                  const std::vector<std::pair<std::size_t, std::size_t>>& constraints,
                                  const Step3Refinement& criteria) {
  DomainTriangulation out;
  DomainCdt<B> d;
  if (out.error = d.build(points, constraints); !out.error.empty()) return out;
  d.flood();
  Refiner<B> refiner(d, points, constraints, criteria, out.refinement);
  if (out.error = refiner.run(); !out.error.empty()) return out;
  // Guard edges were never split (checked, not assumed), and the depths are
  // recomputed from the constraints as triangulate_domain() does.
  if (out.error = d.check_edges(constraints, criteria.guard_constraints); !out.error.empty()) {
    out.error = "step 3 refinement split a guard edge";
    return out;
  }
  d.flood();
  d.collect(out);
  std::vector<QP> q;
  for (const auto& f : out.faces) {
    QP a{B::to_rational(points[f[0]].x), B::to_rational(points[f[0]].y)};
    QP b{B::to_rational(points[f[1]].x), B::to_rational(points[f[1]].y)};
    QP c{B::to_rational(points[f[2]].x), B::to_rational(points[f[2]].y)};
    if (refiner.bad(a, b, c, f[0], f[1], f[2])) ++out.refinement.bad_left;
  }
  return out;
}

template DomainTriangulation triangulate_domain<ExactBackend>(const std::vector<Vec2<ExactBackend::FT>>&,
                                                              const std::vector<std::pair<std::size_t, std::size_t>>&);
template DomainTriangulation triangulate_domain<FloatBackend>(const std::vector<Vec2<double>>&,
                                                              const std::vector<std::pair<std::size_t, std::size_t>>&);
template DomainTriangulation refine_domain<ExactBackend>(std::vector<Vec2<ExactBackend::FT>>&,
                                                         const std::vector<std::pair<std::size_t, std::size_t>>&,
                                                         const Step3Refinement&);
template DomainTriangulation refine_domain<FloatBackend>(std::vector<Vec2<double>>&,
                                                         const std::vector<std::pair<std::size_t, std::size_t>>&,
                                                         const Step3Refinement&);

}  // namespace bguard
