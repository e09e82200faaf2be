// The objective of App. C.1 per element: E_conf at the quadrature points of
// App. B, as least-squares residuals r_i = sqrt(w_i (E_conf(xi_i) - 2)) (so
// that sum r_i^2 = the integral of E_conf - 2 and the Gauss-Newton Hessian
// J_r^T J_r is positive semi-definite, issue 12), from the element's
// variables (optimize/mesh_model.hpp). Templated for Ceres' Jets; the double
// instantiation also certifies the element's exact net (optimize/certify.hpp)
// and returns false when it cannot, so that Ceres rejects the step.
#pragma once

#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "optimize/certify.hpp"
#include "optimize/conformal_energy.hpp"
#include "optimize/curve_pieces.hpp"
#include "optimize/mesh_model.hpp"

namespace bguard::opt {

/// Keeps sqrt differentiable where E_conf = 2 exactly (an ideal element).
inline constexpr double kResidualFloor = 1e-12;
/// Weight of the det J uniformity term relative to E_conf. Measured on C
/// instances (8, 10 and 100 curves, both backends): 0 let the min scaled
/// Jacobian fall (2.7e-5 -> 3.8e-7 on C8 while max E_conf fell to 14); 0.1
/// and 1 raised it (to 5.6e-3 and 4.6e-2 there) at a max E_conf within 2x
/// of the weight 0 one; 1 is used.
inline constexpr double kDetUniformityWeight = 1.0;

/// A per-thread scratch vector of T (slot < 8); its contents are the caller's
/// until the next call with the same slot.
template <class T>
std::vector<T>& scratch_buffer(int slot) {
  thread_local std::array<std::vector<T>, 8> buffers;
  return buffers[std::size_t(slot)];
}

struct ElementEnergy {
  const MeshModel* model = nullptr;
  const BasisTable* basis = nullptr;
  std::size_t t = 0;
  std::vector<int> blocks;            ///< global block ids, in parameter order
  std::array<int, 3> vloc{-1, -1, -1};  ///< local parameter index of each corner's block
  std::array<int, 3> eloc{-1, -1, -1};
  int floc = -1;
  bool certify = true;                ///< double path: certify the exact net
  CertifyStats* stats = nullptr;
  MeshModel::BlockValues* scratch = nullptr;  ///< the model's values, this element's substituted
  const EnclosureCache* cache = nullptr;      ///< enclosures for the certificate's first stage

  ElementEnergy(const MeshModel& m, const BasisTable& b, std::size_t tri) : model(&m), basis(&b), t(tri) {
    blocks = m.triangle_blocks(tri);
    auto local = [&](int b) {
      for (std::size_t i = 0; i < blocks.size(); ++i)
        if (blocks[i] == b && b >= 0) return int(i);
      return -1;
    };
    const auto& T = m.input().triangles[tri];
    for (int k = 0; k < 3; ++k) {
      vloc[std::size_t(k)] = local(m.vertices()[std::size_t(T[std::size_t(k)])].block);
      eloc[std::size_t(k)] = local(m.edges()[std::size_t(m.triangle_refs()[tri].edge[std::size_t(k)])].block);
    }
    if (!m.faces().empty()) floc = local(m.faces()[tri].block);
  }

  /// The element's net in number type T (x, y, w: per control point; w only
  /// for rational meshes).
  template <class T>
  void net(T const* const* params, T* x, T* y, T* w) const {
    const MeshModel& m = *model;
    const int n = m.degree();
    const auto& tri = m.input().triangles[t];
    std::array<T, 3> cx, cy;
    for (int k = 0; k < 3; ++k) {
      const VertexVar& v = m.vertices()[std::size_t(tri[std::size_t(k)])];
      const int l = vloc[std::size_t(k)];
      switch (v.kind) {
        case VertexKind::fixed: cx[k] = T(v.pd.x), cy[k] = T(v.pd.y); break;
        case VertexKind::free: cx[k] = params[l][0], cy[k] = params[l][1]; break;
        case VertexKind::on_side:
          cx[k] = v.axis == 0 ? params[l][0] : T(v.pd.x);
          cy[k] = v.axis == 1 ? params[l][0] : T(v.pd.y);
          break;
        case VertexKind::on_curve:
          curve_point_in(m.curve_doubles()[std::size_t(v.curve)], params[l][0], &cx[k], &cy[k]);
          break;
      }
    }
    // Per-thread scratch (one set per number type): the cost function runs
    // once per element, Jet lane group and solver iteration, and allocating
    // these per call was ~10 % of the instructions (callgrind, C100).
    std::vector<T>& ex = scratch_buffer<T>(0);
    std::vector<T>& ey = scratch_buffer<T>(1);
    std::vector<T>& ew = scratch_buffer<T>(2);
    ex.resize(std::size_t(n + 1)), ey.resize(ex.size()), ew.resize(ex.size());
    const std::size_t per = triangle_point_count(n);
    for (int k = 0; k < 3; ++k) {
      const EdgeVar& e = m.edges()[std::size_t(m.triangle_refs()[t].edge[std::size_t(k)])];
      const bool fwd = m.triangle_refs()[t].forward[std::size_t(k)];
      const int ia = fwd ? k : (k + 1) % 3, ib = fwd ? (k + 1) % 3 : k;
      for (int s = 0; s <= n && m.rational(); ++s) ew[std::size_t(s)] = T(e.wd[std::size_t(s)]);
      if (e.kind == EdgeKind::curve) {
        auto param = [&](int end) -> T {
          const VertexVar& v = m.vertices()[std::size_t(end ? e.b : e.a)];
          if (v.kind == VertexKind::on_curve && v.curve == e.curve) return params[vloc[std::size_t(end ? ib : ia)]][0];
          return T((end ? e.tb : e.ta).get_d());
        };
        piece_in(m.curve_doubles()[std::size_t(e.curve)], param(0), param(1), n, ex.data(), ey.data(), ew.data());
      } else if (e.kind == EdgeKind::linear) {
        for (int s = 0; s <= n; ++s) {
          ex[std::size_t(s)] = cx[ia] + e.lambda_d[std::size_t(s)] * (cx[ib] - cx[ia]);
          ey[std::size_t(s)] = cy[ia] + e.lambda_d[std::size_t(s)] * (cy[ib] - cy[ia]);
        }
      } else {
        const int l = eloc[std::size_t(k)];
        for (int s = 1; s < n; ++s) ex[std::size_t(s)] = params[l][2 * (s - 1)], ey[std::size_t(s)] = params[l][2 * (s - 1) + 1];
      }
      ex[0] = cx[ia], ey[0] = cy[ia], ex[std::size_t(n)] = cx[ib], ey[std::size_t(n)] = cy[ib];
      const std::vector<std::size_t>& lay = layouts()[std::size_t(k)];
      for (int s = 0; s <= n; ++s) {
        const std::size_t src = std::size_t(fwd ? s : n - s);
        x[lay[std::size_t(s)]] = ex[src];
        y[lay[std::size_t(s)]] = ey[src];
        if (m.rational()) w[lay[std::size_t(s)]] = ew[src];
      }
    }
    const std::vector<std::size_t>& inner = layouts()[3];
    for (std::size_t i = 0; i < inner.size(); ++i) {
      const std::size_t pos = inner[i];
      const FaceVar& f = m.faces()[t];
      if (f.affine) {
        x[pos] = cx[0] + f.ab_d[i][0] * (cx[1] - cx[0]) + f.ab_d[i][1] * (cx[2] - cx[0]);
        y[pos] = cy[0] + f.ab_d[i][0] * (cy[1] - cy[0]) + f.ab_d[i][1] * (cy[2] - cy[0]);
      } else {
        x[pos] = params[floc][2 * i], y[pos] = params[floc][2 * i + 1];
      }
      if (m.rational()) w[pos] = T(m.input().weights[t * per + pos].get_d());
    }
  }

  /// Residuals per element: the E_conf samples, then the det uniformity samples.
  static std::size_t residual_count(const BasisTable& b) { return 2 * b.rule.size(); }

  template <class T>
  bool operator()(T const* const* params, T* residuals) const {
    const std::size_t per = basis->per, K = basis->rule.size();
    std::vector<T>& x = scratch_buffer<T>(3);
    std::vector<T>& y = scratch_buffer<T>(4);
    std::vector<T>& w = scratch_buffer<T>(5);
    std::vector<T>& det = scratch_buffer<T>(6);
    x.resize(per), y.resize(per), w.resize(model->rational() ? per : 0), det.resize(K);
    net(params, x.data(), y.data(), w.data());
    T mean(0.0);
    for (std::size_t k = 0; k < K; ++k) {
      T e;
      if (!energy_at(*basis, k, x.data(), y.data(), model->rational() ? w.data() : static_cast<const T*>(nullptr), &e,
                     &det[k])) {
        if constexpr (std::is_same_v<T, double>)
          if (stats) ++stats->refused, ++stats->calls, stats->refused_triangles.push_back(t);  // det J <= 0 at a sample point
        return false;
      }
      T v = e - 2.0;
      if (v < 0.0) v = v * 0.0;
      using std::sqrt;
      residuals[k] = sqrt(basis->rule[k].weight * v + kResidualFloor);
      mean += basis->rule[k].weight * det[k];
    }
    mean /= basis->total_weight;
    // Uniformity of det J within the element (docs/design.md): E_conf is
    // pointwise scale invariant, so alone it lets det J fall towards 0 near a
    // corner while every sample stays conformal; d/m + m/d - 2 >= 0 (0 iff
    // d = m, the element mean) is scale invariant too.
    for (std::size_t k = 0; k < K; ++k) {
      T u = det[k] / mean + mean / det[k] - 2.0;
      if (u < 0.0) u = u * 0.0;
      using std::sqrt;
      residuals[K + k] = sqrt(kDetUniformityWeight * basis->rule[k].weight * u + kResidualFloor);
    }
    if constexpr (std::is_same_v<T, double>) {
      if (certify && scratch && stats) {
        for (std::size_t i = 0; i < blocks.size(); ++i) (*scratch)[std::size_t(blocks[i])] = params[i];
        return certify_element(*model, t, *scratch, *stats, nullptr, cache);
      }
    }
    return true;
  }

  const std::array<std::vector<std::size_t>, 4>& layouts() const {
    thread_local int n_cached = -1;
    thread_local std::array<std::vector<std::size_t>, 4> lay;
    if (n_cached != model->degree()) {
      n_cached = model->degree();
      for (int k = 0; k < 3; ++k) lay[std::size_t(k)] = edge_layout(n_cached, k);
      lay[3] = interior_layout(n_cached);
    }
    return lay;
  }
};

}  // namespace bguard::opt
