// Internal: the papers' figures as named instances (BG 2020 Figs. 3, 15, 16,
// 17, 19; RBG 2022 Figs. 7, 8, 9, 10). Deterministic; no randomness.
#pragma once

#include <string>
#include <vector>

#include "core/curve_set.hpp"

namespace bguard::gen {

struct NamedInstance {
  std::string name;  ///< file stem
  CurveSet set;
};

/// The instances of named dataset `name` (e.g. "bg-fig16"), in a fixed order;
/// empty for an unknown name. Not yet proven (the caller proves them).
std::vector<NamedInstance> named_instances(const std::string& name);

}  // namespace bguard::gen
