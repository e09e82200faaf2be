#include "backends/triangulate_domain.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/mpq_class.h>

#include <list>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"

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
  static K::FT ft(const Rational& q) { return K::FT(K::FT::ET(q)); }
  static K::Point_2 point(const Vec2<ExactBackend::FT>& p) { return {ft(p.x.rational()), ft(p.y.rational())}; }
};

struct FaceInfo {
  int depth = -1;
};

}  // namespace

template <Backend B>
DomainTriangulation triangulate_domain(const std::vector<Vec2<typename B::FT>>& points,
                                       const std::vector<std::pair<std::size_t, std::size_t>>& constraints) {
  using K = typename KernelOf<B>::K;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, K>;
  using Fb0 = CGAL::Constrained_triangulation_face_base_2<K>;
  using Fb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K, Fb0>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

  DomainTriangulation out;
  CDT cdt;
  std::vector<std::pair<typename K::Point_2, std::size_t>> input;
  input.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) input.emplace_back(KernelOf<B>::point(points[i]), i);
  cdt.insert(input.begin(), input.end());
  if (cdt.number_of_vertices() != points.size()) {
    out.error = "duplicate points in the triangulation input";
    return out;
  }
  std::vector<typename CDT::Vertex_handle> handle(points.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) handle[v->info()] = v;
  try {
    for (const auto& [a, b] : constraints) cdt.insert_constraint(handle[a], handle[b]);
  } catch (const typename CDT::Intersection_of_constraints_exception&) {
    out.error = "two envelope edges cross (an envelope conflict survived step 2)";
    return out;
  }
  if (cdt.number_of_vertices() != points.size()) {
    out.error = "constraint intersections created new vertices";
    return out;
  }
  for (const auto& [a, b] : constraints) {
    typename CDT::Face_handle f;
    int idx;
    if (!cdt.is_edge(handle[a], handle[b], f, idx)) {
      out.error = "a point lies on an envelope edge and splits it (degenerate envelopes)";
      return out;
    }
  }
  // Nesting depth by flood fill across constrained edges (parity of crossings).
  std::list<typename CDT::Face_handle> frontier{cdt.infinite_face()};
  cdt.infinite_face()->info().depth = 0;
  std::list<typename CDT::Face_handle> next_level;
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
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().depth % 2 == 1)
      out.faces.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return out;
}

template DomainTriangulation triangulate_domain<ExactBackend>(const std::vector<Vec2<ExactBackend::FT>>&,
                                                              const std::vector<std::pair<std::size_t, std::size_t>>&);
template DomainTriangulation triangulate_domain<FloatBackend>(const std::vector<Vec2<double>>&,
                                                              const std::vector<std::pair<std::size_t, std::size_t>>&);

}  // namespace bguard
