// Optimisation as the pipeline stage after step (5) (`bguard mesh --optimize`,
// `bguard bench run --optimize`): runs optimize_mesh() on a successful
// PipelineResult and appends its figures as the stage "optimize"
// (backends/pipeline_types.hpp: stages are named, timed and counted; key
// "optimize", failed step Step::optimize). The mesh is replaced by the
// optimised one; a refused or failed optimisation fails the run in that stage.
#pragma once

#include <string>

#include "backends/pipeline_types.hpp"
#include "optimize/optimize.hpp"

namespace bguard::opt {

/// Parses the value of --optimize: comma-separated "target=L", "adaptive=LMIN:LMAX",
/// "iterations=K", "keep-straight", or "default". The empty string on success, else the reason.
std::string parse_stage_spec(const std::string& spec, OptimizeOptions& out);

template <class FT>
void run_optimize_stage(PipelineResult<FT>& r, const CurveSet& curves, const OptimizeOptions& opt);

extern template void run_optimize_stage<Rational>(PipelineResult<Rational>&, const CurveSet&, const OptimizeOptions&);
extern template void run_optimize_stage<double>(PipelineResult<double>&, const CurveSet&, const OptimizeOptions&);

}  // namespace bguard::opt
