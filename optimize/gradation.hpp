// Mesh gradation (BG 2020 Sec. 4.3, App. C.3): the per-vertex target edge
// length field l(v) that drives split and collapse.
//  * uniform: l(v) = L everywhere;
//  * adaptive [l_min, l_max]: l(v) = l_max initially; after each iteration a
//    bad vertex (an adjacent element with max E_conf > E_thres) gets
//    l(v) / 2, a good one 3/2 l(v), both clamped to [l_min, l_max]. E_thres
//    starts at the initial mesh's max E_conf and is halved after each
//    iteration, clamped at 4 (App. C.3: 3 "commonly more than doubles the
//    mesh complexity").
// The field is updated after the whole iteration (Sec. 4.3: "after instead
// of already during one iteration").
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "core/mesh.hpp"
#include "optimize/conformal_energy.hpp"

namespace bguard::opt {

/// E_thres never goes below this (App. C.3).
inline constexpr double kThresholdClamp = 4.0;

struct SizingField {
  std::optional<double> uniform;                       ///< --target-length L
  std::optional<std::pair<double, double>> adaptive;   ///< --adaptive LMIN,LMAX
};

/// l(v) for every vertex at the start.
std::vector<double> initial_targets(const SizingField& s, std::size_t vertices);

/// E_thres of iteration `iteration` (0-based) from the initial max E_conf.
double threshold(double initial_max_econf, int iteration);

/// Max E_conf of every element at the objective's sample points (doubles).
std::vector<double> element_max_econf(const Mesh<Rational>& mesh, const BasisTable& basis);

/// The adaptive update of App. C.3 (no-op for uniform sizing). Returns how
/// many vertices changed their target.
std::size_t update_targets(const SizingField& s, const Mesh<Rational>& mesh, const std::vector<double>& econf_max,
                           double e_thres, std::vector<double>& targets);

}  // namespace bguard::opt
