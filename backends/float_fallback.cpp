#include "backends/float_fallback.hpp"

#include "core/mesh.hpp"
#include "verify/jacobian_bound.hpp"

namespace bguard::float_fallback {

Vec2<double> exact_intersection(const Vec2<double>& p, const Vec2<double>& u, const Vec2<double>& q,
                                const Vec2<double>& v) {
  ++fallback_stats().intersections;
  const Vec2<Rational> P = convert<Rational>(p), U = convert<Rational>(u), Q = convert<Rational>(q),
                       W = convert<Rational>(v);
  const Rational s = cross(Vec2<Rational>(Q - P), W) / cross(U, W);
  return convert<double>(Vec2<Rational>(P + s * U));
}

std::string point_string(const Vec2<double>& p) {
  return "(" + double_to_string(p.x) + ", " + double_to_string(p.y) + ")";
}

namespace {
int det_certificate_of(Mesh<Rational>& m, std::string& where);
}

int det_certificate(const Vec2<double>* net, const double* weights, int n, std::string& where) {
  Mesh<Rational> m;
  m.degree = n;
  const std::size_t per = triangle_point_count(n);
  m.triangles.push_back({0, 1, 2});
  m.control_points.reserve(per);
  for (std::size_t k = 0; k < per; ++k) m.control_points.push_back(convert<Rational>(net[k]));
  if (weights)
    for (std::size_t k = 0; k < per; ++k) m.weights.push_back(rational_from_double(weights[k]));
  return det_certificate_of(m, where);
}

int det_certificate(const Vec2<Rational>* net, const Rational* weights, int n, std::string& where) {
  Mesh<Rational> m;
  m.degree = n;
  const std::size_t per = triangle_point_count(n);
  m.triangles.push_back({0, 1, 2});
  m.control_points.assign(net, net + per);
  if (weights) m.weights.assign(weights, weights + per);
  return det_certificate_of(m, where);
}

int det_certificate(const Vec2<InlineRational>* net, const InlineRational* weights, int n, std::string& where) {
  Mesh<Rational> m;
  m.degree = n;
  const std::size_t per = triangle_point_count(n);
  m.triangles.push_back({0, 1, 2});
  for (std::size_t k = 0; k < per; ++k) m.control_points.push_back(convert<Rational>(net[k]));
  if (weights)
    for (std::size_t k = 0; k < per; ++k) m.weights.push_back(weights[k].rational());
  return det_certificate_of(m, where);
}

namespace {
int det_certificate_of(Mesh<Rational>& m, std::string& where) {
  verify::JacobianBoundOptions opt;
  opt.max_subdivisions = 256;  // bounded time per element; undecided is then said as such
  const verify::ElementBound b = verify::jacobian_bound(m, 0, opt);
  switch (b.status) {
    case verify::ElementStatus::certified_regular:
      where = "det J certified > 0";
      return 1;
    case verify::ElementStatus::certified_irregular:
      where = b.nonpositive_weight ? "a weight is not positive"
                                   : "det J <= 0 at a corner of the element or of a sub-triangle (lower bound " +
                                         double_to_string(b.lower_bound) + ")";
      return -1;
    case verify::ElementStatus::undecided:
      break;
  }
  where = "det J not decided after " + std::to_string(b.subdivisions) + " subdivisions (lower bound " +
          double_to_string(b.lower_bound) + ")";
  return 0;
}
}  // namespace

}  // namespace bguard::float_fallback
