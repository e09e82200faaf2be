#include "verify/continuity.hpp"

#include "verify/mesh_edges.hpp"

namespace bguard::verify {

CheckResult check_continuity(const Mesh<Rational>& mesh) {
  CheckResult r;
  r.name = "continuity";
  r.note = "shared edges compared exactly (points and weights); corners compared with the vertex table";
  const int n = mesh.degree;
  const std::size_t per = mesh.points_per_triangle();
  const std::size_t corner[3] = {bernstein_index(n, n, 0), bernstein_index(n, 0, n), bernstein_index(n, 0, 0)};
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (mesh.control_points[t * per + corner[c]] != mesh.vertices[mesh.triangles[t][c]])
        r.add("corner_mismatch", "triangle " + std::to_string(t) + ": corner control point " + std::to_string(c) +
                                     " differs from vertex " + std::to_string(mesh.triangles[t][c]),
              std::int64_t(t));
  std::vector<std::vector<std::size_t>> epos(3);
  for (int e = 0; e < 3; ++e) epos[e] = edge_positions(n, e);
  for (const auto& [key, uses] : build_edge_map(mesh)) {
    if (uses.size() != 2) continue;  // boundary or non-manifold: partition check
    const EdgeUse &a = uses[0], &b = uses[1];
    const std::size_t ba = std::size_t(a.triangle) * per, bb = std::size_t(b.triangle) * per;
    // Same direction when both run the same way (an orientation error, but the
    // points are still compared in a common direction).
    const bool reversed = a.forward != b.forward;
    bool pts = true, wts = true;
    for (int s = 0; s <= n; ++s) {
      const std::size_t pa = ba + epos[a.edge][s], pb = bb + epos[b.edge][reversed ? n - s : s];
      if (mesh.control_points[pa] != mesh.control_points[pb]) pts = false;
      if (!mesh.weights.empty() && mesh.weights[pa] != mesh.weights[pb]) wts = false;
    }
    const std::string what = "edge (" + std::to_string(key.first) + ", " + std::to_string(key.second) +
                             ") shared by triangles " + std::to_string(a.triangle) + " and " +
                             std::to_string(b.triangle);
    if (!pts) r.add("edge_mismatch", what + ": edge control points differ", a.triangle);
    if (!wts) r.add("weight_mismatch", what + ": edge weights differ", a.triangle);
  }
  return r;
}

}  // namespace bguard::verify
