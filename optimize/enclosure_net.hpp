// Interval enclosures of an element's exact net under a state (the first
// stage of the certificate without rational arithmetic). Every enclosure
// contains the number that MeshModel::exact_net() would produce: moved
// variables are doubles (point intervals), unmoved ones the input's exact
// numbers (enclosed once), curve pieces are de Casteljau in interval
// arithmetic on enclosures of the curve's exact homogeneous points, linear
// and affine points likewise; for a float mesh each constructed number is
// widened by one ulp on both sides, which contains its nearest double.
// The certificate (optimize/certify.hpp) runs verify::jacobian_filter on
// these and falls back to the exact net only when the filter is undecided.
#pragma once

#include <vector>

#include "optimize/mesh_model.hpp"
#include "verify/jacobian_bound.hpp"

namespace bguard::opt {

/// Precomputed enclosures of a model's exact input numbers.
class EnclosureCache {
 public:
  explicit EnclosureCache(const MeshModel& m);
  /// Enclosures of triangle t's net (x, y; w for rational meshes). False when
  /// an input is not finite or the intervals cannot tell that no curve or
  /// side edge runs backwards (then the exact net decides).
  bool net(std::size_t t, const MeshModel::BlockValues& values, std::vector<verify::Enclosure>& x,
           std::vector<verify::Enclosure>& y, std::vector<verify::Enclosure>& w) const;

 private:
  struct Interval;  // CGAL::Interval_nt<false>, kept out of the header
  const MeshModel* m_;
  std::vector<std::vector<double>> block_lo_, block_hi_;   ///< enclosures of Block::original
  std::vector<std::array<double, 4>> vertex_;              ///< enclosure of each vertex's input position
  std::vector<std::vector<std::array<double, 4>>> edge_p_;  ///< of each edge's input points
  std::vector<std::vector<std::array<double, 2>>> edge_w_, edge_lambda_;
  std::vector<std::vector<std::array<double, 4>>> face_ab_;
  std::vector<std::array<double, 2>> weights_;             ///< of the mesh's weights
  std::vector<std::vector<std::array<double, 2>>> curve_h_;  ///< per curve: hx, hy, hw enclosures (3 per point)
  std::vector<std::array<double, 2>> vertex_t_;            ///< on_curve: enclosure of the input t
  std::vector<std::array<double, 4>> edge_t_;              ///< curve edges: enclosures of ta, tb
};

}  // namespace bguard::opt
