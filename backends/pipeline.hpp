// The complete meshing algorithm of BG Sec. 3.4, generic over the backend:
// input checks (Sec. 3.1) -> (1) bisect until guardable -> (2) resolve
// envelope conflicts -> (3) triangulate -> (4) curved elements -> (5)
// straight elements. Never throws for bad data: failures are results with the
// failing step and a reason.
#pragma once

#include <string>
#include <string_view>

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/pipeline_types.hpp"
#include "core/curve_set.hpp"

namespace bguard {

/// The construction a run uses: `requested`, or for automatic bg when every
/// curve is polynomial and rbg when any is rational.
ConstructionId resolve_construction(ConstructionId requested, const CurveSet& input);

/// Runs the construction opt.construction (resolved) on backend B.
template <Backend B>
PipelineResult<typename B::MeshFT> run_pipeline(const CurveSet& input, const PipelineOptions& opt);

extern template PipelineResult<Rational> run_pipeline<ExactBackend>(const CurveSet&, const PipelineOptions&);
extern template PipelineResult<double> run_pipeline<FloatBackend>(const CurveSet&, const PipelineOptions&);

/// Run-time selection by name (B::name): calls f(B{}) for the backend named
/// `name` and returns true, or returns false for an unknown name. The one
/// place where a backend is registered for the command line and the harness.
template <class F>
bool with_backend(std::string_view name, F&& f) {
  if (name == ExactBackend::name) return f(ExactBackend{}), true;
  if (name == FloatBackend::name) return f(FloatBackend{}), true;
  return false;
}

/// The registered names, "exact, float", for messages.
inline std::string backend_names() { return std::string(ExactBackend::name) + ", " + FloatBackend::name; }

}  // namespace bguard
