#include "optimize/pipeline_stage.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>

namespace bguard::opt {

namespace {
bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}
}  // namespace

std::string parse_stage_spec(const std::string& spec, OptimizeOptions& out) {
  std::size_t i = 0;
  while (i <= spec.size()) {
    const std::size_t j = std::min(spec.find(',', i), spec.size());
    const std::string item = spec.substr(i, j - i);
    i = j + 1;
    if (item.empty() || item == "default") continue;
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), val = eq == std::string::npos ? "" : item.substr(eq + 1);
    double v = 0, w = 0;
    if (key == "keep-straight" && eq == std::string::npos) out.keep_straight = true;
    else if (key == "target" && parse_double(val, v)) out.target_length = v;
    else if (key == "iterations" && parse_double(val, v) && v >= 0 && v == std::floor(v) && v < 1e6) out.iterations = int(v);
    else if (key == "remesh" && parse_double(val, v) && v >= 0 && v == std::floor(v) && v < 1e6) out.remesh_iterations = int(v);
    else if (key == "adaptive" && val.find(':') != std::string::npos && parse_double(val.substr(0, val.find(':')), v) &&
             parse_double(val.substr(val.find(':') + 1), w))
      out.adaptive = std::make_pair(v, w);
    else
      return "--optimize: cannot read '" + item + "' (target=L, adaptive=LMIN:LMAX, iterations=K, remesh=R, keep-straight)";
  }
  return validate(out);
}

template <class FT>
void run_optimize_stage(PipelineResult<FT>& r, const CurveSet& curves, const OptimizeOptions& opt) {
  if (!r.ok) return;
  const auto t0 = std::chrono::steady_clock::now();
  StageStats& st = r.stats.stage("optimize");
  const bool doubles = std::is_same_v<FT, double>;
  OptimizeResult o = optimize_mesh(exact_copy(r.mesh), curves, doubles, opt, /*quality=*/false);
  const GeometricStats& g = o.stats.geometric;
  st.count("iterations") = std::size_t(std::max(0, g.iterations));
  st.count("steps_accepted") = std::size_t(g.accepted_steps);
  st.count("steps_refused_irregular") = std::size_t(g.rejected_irregular);
  st.count("steps_refused_no_decrease") = std::size_t(g.rejected_other);
  st.count("certified_elements") = g.certify.calls - g.certify.refused;
  st.count("refused_elements") = g.certify.refused;
  st.count("vertices_on_curve") = o.stats.vertices_on_curve;
  st.count("free_scalars") = o.stats.variables;
  const RemeshStats& rs = o.stats.remesh;
  st.count("remesh_iterations") = rs.iterations.size();
  st.count("splits") = rs.split.done;
  st.count("splits_refused_irregular") = rs.split.refused_irregular;
  st.count("collapses") = rs.collapse.done;
  st.count("collapses_refused_irregular") = rs.collapse.refused_irregular;
  st.count("collapses_refused_e_limit") = rs.collapse.refused_limit;
  st.count("flips") = rs.flip.done;
  st.count("flips_refused_irregular") = rs.flip.refused_irregular;
  st.count("flips_refused_e_limit") = rs.flip.refused_limit;
  st.count("elements_out") = o.outcome == OptimizeResult::Outcome::ok ? o.mesh.triangles.size() : 0;
  if (o.outcome != OptimizeResult::Outcome::ok) {
    r.ok = false;
    r.failed_step = Step::optimize;
    r.reason = "optimize: " + o.reason;
  } else if constexpr (std::is_same_v<FT, double>) {
    r.mesh = to_double_mesh(o.mesh);
  } else {
    r.mesh = std::move(o.mesh);
  }
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.stats.ms_total += st.ms;
}

template void run_optimize_stage<Rational>(PipelineResult<Rational>&, const CurveSet&, const OptimizeOptions&);
template void run_optimize_stage<double>(PipelineResult<double>&, const CurveSet&, const OptimizeOptions&);

}  // namespace bguard::opt
