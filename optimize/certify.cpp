#include "optimize/certify.hpp"

#include <cmath>
#include <limits>

#include "optimize/enclosure_net.hpp"
#include "verify/jacobian_bound.hpp"

namespace bguard::opt {

namespace {

/// Enclosure of an exact number: the double itself when it is one (every
/// moved variable, every number of a float mesh), else one ulp around it.
verify::Enclosure enclosure(const Rational& q) {
  double d;
  if (exact_double(q, &d)) return {d, d};
  const double t = q.get_d();  // truncated toward zero
  if (!std::isfinite(t)) return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  const double away = std::nextafter(t, sgn(q) > 0 ? std::numeric_limits<double>::infinity()
                                                   : -std::numeric_limits<double>::infinity());
  return sgn(q) > 0 ? verify::Enclosure{t, away} : verify::Enclosure{away, t};
}

/// The two exact-number stages: the double-interval filter on one-ulp
/// enclosures of the exact numbers, then the verifier's exact bound.
bool certify_exact(int n, const std::vector<Vec2<Rational>>& p, const std::vector<Rational>* wp, CertifyStats& stats,
                   std::size_t t, double* lower_bound) {
  const bool rational = wp != nullptr;
  auto refuse = [&] {
    ++stats.refused;
    if (t != std::size_t(-1)) stats.refused_triangles.push_back(t);
    return false;
  };
  thread_local std::vector<verify::Enclosure> ex, ey, ew;
  ex.resize(p.size()), ey.resize(p.size()), ew.resize(rational ? p.size() : 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ex[i] = enclosure(p[i].x);
    ey[i] = enclosure(p[i].y);
    if (rational) ew[i] = enclosure((*wp)[i]);
  }
  double lb = 0;
  const int s = verify::jacobian_filter(n, ex.data(), ey.data(), rational ? ew.data() : nullptr, &lb);
  if (s != 0) {
    ++stats.filter_decided;
    if (s < 0) return refuse();
    if (lower_bound) *lower_bound = lb;
    return true;
  }
  verify::JacobianBoundOptions opt;
  opt.max_subdivisions = kCertifySubdivisions;
  const verify::ElementBound b = verify::jacobian_bound(n, p.data(), rational ? wp->data() : nullptr, opt);
  ++stats.exact_decided;
  if (b.status != verify::ElementStatus::certified_regular) return refuse();
  if (lower_bound) *lower_bound = b.lower_bound;
  return true;
}

}  // namespace

bool certify_element(const MeshModel& m, std::size_t t, const MeshModel::BlockValues& values, CertifyStats& stats,
                     double* lower_bound, const EnclosureCache* cache) {
  ++stats.calls;
  if (cache) {
    thread_local std::vector<verify::Enclosure> cx, cy, cw;
    if (!cache->net(t, values, cx, cy, cw)) ++stats.enclosure_undecided;
    else {
      double lb = 0;
      const int s = verify::jacobian_filter(m.degree(), cx.data(), cy.data(), m.rational() ? cw.data() : nullptr, &lb);
      if (s <= 0) ++stats.interval_filter_undecided;
      if (s > 0) {
        ++stats.filter_decided;
        if (lower_bound) *lower_bound = lb;
        return true;
      }
    }
  }
  thread_local std::vector<Vec2<Rational>> p;
  thread_local std::vector<Rational> w;
  if (!m.exact_net(t, values, p, w)) {
    ++stats.refused, stats.refused_triangles.push_back(t);
    return false;
  }
  return certify_exact(m.degree(), p, m.rational() ? &w : nullptr, stats, t, lower_bound);
}

bool certify_net(int n, const std::vector<Vec2<Rational>>& p, const std::vector<Rational>& w, CertifyStats& stats) {
  ++stats.calls;
  return certify_exact(n, p, w.empty() ? nullptr : &w, stats, std::size_t(-1), nullptr);
}

bool certify_all(const MeshModel& m, const MeshModel::BlockValues& values, CertifyStats& stats,
                 const EnclosureCache* cache) {
  for (std::size_t t = 0; t < m.triangles(); ++t)
    if (!certify_element(m, t, values, stats, nullptr, cache)) return false;
  return true;
}

}  // namespace bguard::opt
