// The complete meshing algorithm of BG Sec. 3.4, generic over the backend:
// input checks (Sec. 3.1) -> (1) bisect until guardable -> (2) resolve
// envelope conflicts -> (3) triangulate -> (4) curved elements -> (5)
// straight elements. Never throws for bad data: failures are results with the
// failing step and a reason.
#pragma once

#include "backends/exact_backend.hpp"
#include "backends/float_backend.hpp"
#include "backends/pipeline_types.hpp"
#include "core/curve_set.hpp"

namespace bguard {

template <Backend B>
PipelineResult<typename B::FT> run_pipeline(const CurveSet& input, const PipelineOptions& opt);

extern template PipelineResult<Rational> run_pipeline<ExactBackend>(const CurveSet&, const PipelineOptions&);
extern template PipelineResult<double> run_pipeline<FloatBackend>(const CurveSet&, const PipelineOptions&);

}  // namespace bguard
