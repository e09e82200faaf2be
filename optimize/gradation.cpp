#include "optimize/gradation.hpp"

#include <algorithm>
#include <cmath>

#include "optimize/element_nets.hpp"

namespace bguard::opt {

std::vector<double> initial_targets(const SizingField& s, std::size_t vertices) {
  const double l = s.uniform ? *s.uniform : s.adaptive ? s.adaptive->second : 0.0;
  return std::vector<double>(vertices, l);
}

double threshold(double initial_max_econf, int iteration) {
  return std::max(kThresholdClamp, std::ldexp(initial_max_econf, -iteration));
}

std::vector<double> element_max_econf(const Mesh<Rational>& mesh, const BasisTable& basis) {
  const std::size_t per = mesh.points_per_triangle();
  std::vector<double> out;
  out.reserve(mesh.triangles.size());
  FaceNet f;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    f.p.assign(mesh.control_points.begin() + std::ptrdiff_t(t * per), mesh.control_points.begin() + std::ptrdiff_t((t + 1) * per));
    f.w.clear();
    if (!mesh.weights.empty())
      f.w.assign(mesh.weights.begin() + std::ptrdiff_t(t * per), mesh.weights.begin() + std::ptrdiff_t((t + 1) * per));
    out.push_back(net_max_econf(basis, f));
  }
  return out;
}

std::size_t update_targets(const SizingField& s, const Mesh<Rational>& mesh, const std::vector<double>& econf_max,
                           double e_thres, std::vector<double>& targets) {
  if (!s.adaptive) return 0;
  const auto [lo, hi] = *s.adaptive;
  std::vector<bool> bad(mesh.vertices.size(), false);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (econf_max[t] > e_thres)
      for (const auto v : mesh.triangles[t]) bad[std::size_t(v)] = true;
  std::size_t changed = 0;
  for (std::size_t v = 0; v < targets.size(); ++v) {
    const double l = std::clamp(bad[v] ? 0.5 * targets[v] : 1.5 * targets[v], lo, hi);
    changed += l != targets[v];
    targets[v] = l;
  }
  return changed;
}

}  // namespace bguard::opt
