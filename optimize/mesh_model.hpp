// The optimisation variables of a certified mesh (BG 2020 App. C.1) and the
// exact reconstruction of every element from them.
//
// Variables (one Ceres parameter block each):
//  * a vertex inside one input curve (every tag on one curve, one parameter t
//    strictly inside the curve's range, two curve edges) slides along it: one
//    variable, t (App. C.1: "derivatives ... taken w.r.t. parameter t");
//  * a vertex on one side of the bbox rectangle slides along that side (one
//    coordinate), the rectangle's corners are fixed;
//  * every other vertex on a curve (curve end points, branch points) is fixed;
//  * an interior vertex is free (x, y);
//  * a curve edge has no variables: its control points (and weights) are
//    always the exact restriction of its input curve to the interval of its
//    end vertices' parameters (optimize/curve_pieces.hpp);
//  * a rectangle side edge, and with --keep-straight every edge away from the
//    curves whose control points lie on its chord, is a fixed linear
//    combination p_s = a + lambda_s (b - a) of its end vertices (BG Sec. 4.1),
//    lambda_s from the input; with --keep-straight a triangle whose three edges
//    are such edges keeps its interior points as fixed affine combinations of
//    its corners;
//  * every other edge control point and interior control point is free (x, y).
// Weights of non-curve control points stay as in the input (rational meshes).
//
// Exactness: a variable still equal to its starting double stands for the
// input's exact value (an exact mesh's rationals are kept until a point moves);
// a moved variable is the exact rational of its double (issue 12: "doubles
// converted exactly"). Float meshes (numbers = double) round every
// constructed point (curve pieces, linear combinations) to nearest, as
// `bguard verify --conformance rounded` requires of curve edges.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/curve_set.hpp"
#include "core/mesh.hpp"
#include "optimize/curve_pieces.hpp"

namespace bguard::opt {


enum class VertexKind { fixed, free, on_curve, on_side };
enum class EdgeKind { curve, linear, free };

/// One Ceres parameter block: its current values (Ceres works on `value`
/// in place), the doubles it started from and the exact input values.
struct Block {
  std::vector<double> value, initial;
  std::vector<Rational> original;
};

struct VertexVar {
  VertexKind kind = VertexKind::fixed;
  int curve = -1;     ///< on_curve
  int axis = -1;      ///< on_side: the coordinate that varies (0 x, 1 y)
  int block = -1;     ///< free (2 values), on_curve (t), on_side (the coordinate)
  Vec2<Rational> p;   ///< input position (exact)
  Vec2<double> pd;    ///< its double
  Rational t;         ///< on_curve: input parameter
};

struct EdgeVar {
  std::int64_t a = 0, b = 0;  ///< end vertices; control points listed from a to b
  EdgeKind kind = EdgeKind::free;
  int curve = -1;             ///< curve edges
  Rational ta, tb;            ///< curve edges: the input parameters at a and b
  std::vector<Rational> lambda;  ///< linear: s = 0..n
  std::vector<double> lambda_d;
  int block = -1;                ///< free: 2 (n - 1) values (inner points x, y)
  std::vector<Vec2<Rational>> p;  ///< input control points a..b
  std::vector<Rational> w;        ///< input weights (rational meshes)
  std::vector<double> wd;
  std::vector<std::size_t> triangles;  ///< the triangles it is an edge of
};

struct FaceVar {
  bool affine = false;        ///< fixed affine combination of the corners
  std::vector<std::array<Rational, 2>> ab;  ///< affine: (alpha, beta) per interior point
  std::vector<std::array<double, 2>> ab_d;
  int block = -1;             ///< free: 2 values per interior point
};

struct TriangleRef {
  std::array<int, 3> edge{};       ///< edge k: corner k -> corner k+1 (a->b, b->c, c->a)
  std::array<bool, 3> forward{};   ///< the edge's a is corner k
};

struct ModelOptions {
  bool keep_straight = false;
  bool doubles = false;  ///< a float mesh: constructed points rounded to nearest
};

/// Why an input mesh cannot be optimised (it does not belong to the curves,
/// is not C0, has an inconsistent tag, a degree that no curve fits, ...).
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class MeshModel {
 public:
  /// Builds the variables; throws ModelError naming the triangle, edge and
  /// curve when the mesh does not belong to the curves.
  MeshModel(const Mesh<Rational>& mesh, const CurveSet& curves, const ModelOptions& opt);

  int degree() const { return n_; }
  bool rational() const { return rational_; }
  bool doubles() const { return opt_.doubles; }
  std::size_t triangles() const { return tris_.size(); }
  const std::vector<Block>& blocks() const { return blocks_; }
  std::vector<Block>& blocks() { return blocks_; }
  const std::vector<VertexVar>& vertices() const { return verts_; }
  const std::vector<EdgeVar>& edges() const { return edges_; }
  const std::vector<FaceVar>& faces() const { return faces_; }
  const std::vector<TriangleRef>& triangle_refs() const { return tris_; }
  const std::vector<CurveDoubles>& curve_doubles() const { return curve_d_; }
  const CurveSet& curves() const { return *curves_; }
  const Mesh<Rational>& input() const { return *mesh_; }

  /// The blocks triangle t depends on, each once, in a fixed order.
  std::vector<int> triangle_blocks(std::size_t t) const;

  /// Values of the blocks, by block id (what Ceres passes, or the model's own).
  using BlockValues = std::vector<const double*>;
  BlockValues current() const;

  /// The exact net of triangle t under `values` (points and, for rational
  /// meshes, weights). False when a curve or side edge would run backwards
  /// (a sliding vertex passed its neighbour; not a regular element either).
  bool exact_net(std::size_t t, const BlockValues& values, std::vector<Vec2<Rational>>& p,
                 std::vector<Rational>& w) const;
  /// A vertex's exact position and (on_curve) parameter under `values`.
  Vec2<Rational> vertex_position(std::size_t v, const BlockValues& values, Rational* t = nullptr) const;

  /// The mesh for `values` (exact numbers; for a float mesh every number is
  /// a double). Tags get the vertices' current parameters.
  Mesh<Rational> to_mesh(const BlockValues& values) const;

  /// Counts for the stats.
  std::size_t count(VertexKind k) const;
  std::size_t count(EdgeKind k) const;

 private:
  Rational value(int block, int i, const BlockValues& values) const;
  /// The curve parameter of edge e's end (0: a, 1: b) under `values`.
  Rational edge_param(const EdgeVar& e, int end, const BlockValues& values) const;
  Rational round_if(const Rational& q) const;

  const Mesh<Rational>* mesh_;
  const CurveSet* curves_;
  ModelOptions opt_;
  int n_ = 1;
  bool rational_ = false;
  std::vector<VertexVar> verts_;
  std::vector<EdgeVar> edges_;
  std::vector<FaceVar> faces_;
  std::vector<TriangleRef> tris_;
  std::vector<Block> blocks_;
  std::vector<CurveDoubles> curve_d_;
  // Last canonical piece per curve edge, keyed by its exact end parameters.
  mutable std::vector<std::pair<Rational, Rational>> cache_key_;
  mutable std::vector<ExactPiece> cache_;
  mutable std::vector<bool> cache_valid_;
};

/// Layout positions of edge k's control points (corner k to corner k+1), s = 0..n.
std::vector<std::size_t> edge_layout(int n, int k);
/// Layout positions of the interior control points (i, j, k >= 1), in layout order.
std::vector<std::size_t> interior_layout(int n);

}  // namespace bguard::opt
