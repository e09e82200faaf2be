// The half-edge mesh of the combinatorial optimisation (BG 2020 Sec. 4.2,
// App. C.2): an OpenMesh triangle mesh whose connectivity the split, collapse
// and flip operators change, with the exact data of the curved mesh as
// properties:
//  * vertex: exact position, its role for conformance (App. C.1 / Sec. 4.2:
//    curve end points and branch points fixed, vertices inside one curve
//    slide along it with parameter t, bbox side vertices slide along the
//    side) and its target edge length l(v) (App. C.2 "Initialization");
//  * edge: the input curve it lies on (if any) with the curve parameter at
//    each end, so that every curve edge can be rebuilt as the exact
//    restriction c([t0, t1]) (Fig. 13 right);
//  * face: the control net (and weights) in the layout of core/mesh.hpp,
//    listed from an anchor corner counter-clockwise.
// OpenMesh's points are the doubles of the vertices: the linear proxy of
// App. C.2 (l(v, w) = |p_v - p_w|) and the valence/angle computations; they
// are never certified or written.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "optimize/mesh_model.hpp"

namespace bguard::opt {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using VH = OMesh::VertexHandle;
using EH = OMesh::EdgeHandle;
using HH = OMesh::HalfedgeHandle;
using FH = OMesh::FaceHandle;

struct VertexData {
  Vec2<Rational> p;
  VertexKind kind = VertexKind::fixed;
  int curve = -1;     ///< on_curve
  Rational t;         ///< on_curve: parameter
  int axis = -1;      ///< on_side: the coordinate that varies (0 x, 1 y)
  double target = 0;  ///< l(v), App. C.2 / C.3
};

struct EdgeData {
  int curve = -1;   ///< the input curve, -1: none
  Rational t_from, t_to;  ///< curve parameters at halfedge 0's from and to vertex
};

struct FaceData {
  VH anchor;  ///< net corner a (the net lists a, b, c counter-clockwise)
  std::vector<Vec2<Rational>> p;
  std::vector<Rational> w;  ///< empty for polynomial meshes
};

/// A new face an operator proposes: corners counter-clockwise and its net
/// in that corner order.
struct FaceNet {
  std::array<VH, 3> corner;
  std::vector<Vec2<Rational>> p;
  std::vector<Rational> w;
};

struct HalfEdgeMesh {
  OMesh om;
  OpenMesh::VPropHandleT<VertexData> vprop;
  OpenMesh::EPropHandleT<EdgeData> eprop;
  OpenMesh::FPropHandleT<FaceData> fprop;
  int n = 1;
  bool rational = false;
  bool doubles = false;          ///< a float mesh: constructed numbers rounded to nearest double
  const CurveSet* curves = nullptr;
  Mesh<Rational> header;         ///< degree, domain, rectangle (no elements)

  VertexData& vd(VH v) { return om.property(vprop, v); }
  const VertexData& vd(VH v) const { return om.property(vprop, v); }
  EdgeData& ed(EH e) { return om.property(eprop, e); }
  const EdgeData& ed(EH e) const { return om.property(eprop, e); }
  FaceData& fd(FH f) { return om.property(fprop, f); }
  const FaceData& fd(FH f) const { return om.property(fprop, f); }

  /// The curve parameter of curve edge e at its end vertex v.
  const Rational& edge_t(EH e, VH v) const;
  /// The face's corners from its anchor, counter-clockwise.
  std::array<VH, 3> corners(FH f) const;
  /// The face's net listed from corner `start` (one of its corners).
  void net_from(FH f, VH start, std::vector<Vec2<Rational>>& p, std::vector<Rational>& w) const;
  /// Edge control points (and weights) from vertex `from` to `to`, read from face f's net.
  void edge_points(FH f, VH from, VH to, std::vector<Vec2<Rational>>& p, std::vector<Rational>& w) const;
  /// The double of a number as the mesh stores it (nearest for float meshes, else exact).
  Rational round_if(const Rational& q) const;
  /// Linear-proxy length of an edge (App. C.2).
  double length(EH e) const;
  /// Whether an edge is on the domain boundary (one face).
  bool boundary(EH e) const { return om.is_boundary(e); }
};

/// The half-edge mesh of a model's current state. `targets`: l(v) per input
/// vertex. Throws ModelError when OpenMesh cannot represent the mesh (a
/// vertex where two regions touch: not a 2-manifold).
HalfEdgeMesh build_half_edge_mesh(const MeshModel& model, const Mesh<Rational>& mesh, const std::vector<double>& targets);

/// The bguard mesh of the half-edge mesh (vertices renumbered, deleted
/// elements skipped) and l(v) per output vertex. Every curve edge is tagged
/// on each of its sides (docs/formats.md).
Mesh<Rational> to_mesh(const HalfEdgeMesh& h, std::vector<double>* targets = nullptr);

/// Net index (i, j, k) -> the same point listed from corner b (j, k, i).
std::vector<std::size_t> rotation_map(int n);

}  // namespace bguard::opt
