#include "optimize/optimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "optimize/certify.hpp"
#include "optimize/newton_majorization.hpp"
#include "verify/quality.hpp"

namespace bguard::opt {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
}  // namespace

std::string validate(const OptimizeOptions& o) {
  if (o.target_length && o.adaptive) return "--target-length and --adaptive exclude each other";
  if (o.target_length && !(std::isfinite(*o.target_length) && *o.target_length > 0))
    return "--target-length must be a positive finite number";
  if (o.adaptive) {
    const auto [lo, hi] = *o.adaptive;
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && lo <= hi))
      return "--adaptive needs LMIN,LMAX with 0 < LMIN <= LMAX (finite)";
  }
  if (o.iterations < 0) return "--iterations must be >= 0";
  if (o.remesh_iterations < 0) return "--remesh-iterations must be >= 0";
  return {};
}

Mesh<double> to_double_mesh(const Mesh<Rational>& e) {
  Mesh<double> m;
  m.degree = e.degree, m.domain = e.domain, m.triangles = e.triangles;
  m.curve_edges = e.curve_edges, m.curved = e.curved;
  m.rectangle = {convert<double>(e.rectangle[0]), convert<double>(e.rectangle[1])};
  for (const auto& v : e.vertices) m.vertices.push_back(convert<double>(v));
  for (const auto& v : e.control_points) m.control_points.push_back(convert<double>(v));
  for (const auto& v : e.weights) m.weights.push_back(number_cast<double>(v));
  return m;
}

QualityFigures quality_figures(const Mesh<Rational>& mesh) {
  QualityFigures f;
  std::vector<double> sj;
  double sum = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const verify::ElementQuality q =
        verify::element_quality(mesh, t, verify::ElementStatus::certified_regular, verify::JacobianBoundOptions{});
    sj.push_back(q.min_scaled_jacobian);
    sum += q.max_conformal_distortion;
    f.econf_max = std::max(f.econf_max, q.max_conformal_distortion);
  }
  f.elements = sj.size();
  if (!sj.empty()) {
    std::sort(sj.begin(), sj.end());
    f.sj_min = sj.front();
    f.sj_median = sj[sj.size() / 2];
    f.econf_mean = sum / double(sj.size());
  }
  return f;
}

OptimizeResult optimize_mesh(const Mesh<Rational>& mesh, const CurveSet& curves, bool doubles,
                             const OptimizeOptions& opt, bool quality) {
  OptimizeResult r;
  const auto t_all = Clock::now();
  OptimizeStats& st = r.stats;
  auto t0 = Clock::now();
  std::optional<MeshModel> model;
  try {
    model.emplace(mesh, curves, ModelOptions{opt.keep_straight, doubles});
  } catch (const ModelError& e) {
    r.outcome = OptimizeResult::Outcome::invalid_input;
    r.reason = e.what();
    return r;
  }
  st.ms_model = ms_since(t0);
  st.vertices_fixed = model->count(VertexKind::fixed);
  st.vertices_free = model->count(VertexKind::free);
  st.vertices_on_curve = model->count(VertexKind::on_curve);
  st.vertices_on_side = model->count(VertexKind::on_side);
  st.edges_curve = model->count(EdgeKind::curve);
  st.edges_linear = model->count(EdgeKind::linear);
  st.edges_free = model->count(EdgeKind::free);
  for (const auto& b : model->blocks()) st.variables += b.value.size();

  // Optimisation needs a valid start: every element certified regular.
  t0 = Clock::now();
  {
    CertifyStats cs;
    const auto values = model->current();
    for (std::size_t t = 0; t < model->triangles(); ++t)
      if (!certify_element(*model, t, values, cs)) {
        r.outcome = OptimizeResult::Outcome::invalid_input;
        r.reason = "triangle " + std::to_string(t) +
                   " is not certified regular (det J bound); optimisation needs a certified mesh";
        return r;
      }
  }
  st.ms_certify_input = ms_since(t0);
  if (quality) {
    t0 = Clock::now();
    st.before = quality_figures(mesh);
    const EnergyFigures e = energy_figures(*model);
    st.before.quad_econf_mean = e.mean, st.before.quad_econf_max = e.max;
    st.ms_quality += ms_since(t0);
  }

  GeometricOptions go;
  go.iterations = opt.iterations;
  go.progress = opt.progress && !(opt.target_length || opt.adaptive);
  if (opt.target_length || opt.adaptive) {
    // Sec. 4.2 / App. C.2-C.3: combinatorial and geometric phases alternate.
    RemeshOptions ro;
    ro.sizing.uniform = opt.target_length;
    ro.sizing.adaptive = opt.adaptive;
    ro.iterations = opt.remesh_iterations;
    ro.geometric = go;
    ro.newton = opt.newton;
    ro.keep_straight = opt.keep_straight;
    ro.doubles = doubles;
    ro.progress = opt.progress;
    RemeshResult rr = remesh(mesh, curves, ro);
    st.remeshed = true;
    st.remesh = rr.stats;
    st.geometric = rr.stats.geometric;
    st.ms_combinatorial = rr.stats.ms_combinatorial;
    st.ms_geometric = rr.stats.ms_geometric;
    if (!rr.ok) {
      r.outcome = OptimizeResult::Outcome::failed;
      r.reason = rr.reason;
      return r;
    }
    r.mesh = std::move(rr.mesh);
    if (quality) {
      t0 = Clock::now();
      st.after = quality_figures(r.mesh);
      const MeshModel final_model(r.mesh, curves, ModelOptions{opt.keep_straight, doubles});
      const EnergyFigures e = energy_figures(final_model);
      st.after.quad_econf_mean = e.mean, st.after.quad_econf_max = e.max;
      st.ms_quality += ms_since(t0);
    }
    st.ms_total = ms_since(t_all);
    r.outcome = OptimizeResult::Outcome::ok;
    return r;
  }
  t0 = Clock::now();
  if (opt.iterations > 0)
    st.geometric = opt.newton ? optimize_geometry_newton(*model, go) : optimize_geometry_ceres(*model, go);
  st.ms_geometric = ms_since(t0);
  if (st.geometric.reverted) {
    r.outcome = OptimizeResult::Outcome::failed;
    r.reason = "geometric optimisation: the final state failed re-certification (reverted)";
    return r;
  }
  t0 = Clock::now();
  r.mesh = model->to_mesh(model->current());
  st.ms_output = ms_since(t0);
  if (quality) {
    t0 = Clock::now();
    st.after = quality_figures(r.mesh);
    const EnergyFigures e = energy_figures(*model);
    st.after.quad_econf_mean = e.mean, st.after.quad_econf_max = e.max;
    st.ms_quality += ms_since(t0);
  }
  st.ms_total = ms_since(t_all);
  r.outcome = OptimizeResult::Outcome::ok;
  return r;
}

namespace {
nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }
nlohmann::ordered_json quality_json(const QualityFigures& q) {
  return {{"elements", q.elements},          {"min_scaled_jacobian", num(q.sj_min)},
          {"median_scaled_jacobian", num(q.sj_median)}, {"e_conf_mean", num(q.econf_mean)},
          {"e_conf_max", num(q.econf_max)},  {"quadrature_e_conf_mean", num(q.quad_econf_mean)},
          {"quadrature_e_conf_max", num(q.quad_econf_max)}};
}
}  // namespace

std::string optimize_stats_json(const OptimizeResult& r, const OptimizeOptions& opt, const std::string& mesh_file,
                                const std::string& curves_file) {
  const OptimizeStats& s = r.stats;
  nlohmann::ordered_json j;
  j["format"] = "bguard-optimize-stats";
  j["version"] = 1;
  j["mesh"] = mesh_file;
  j["curves"] = curves_file;
  j["outcome"] = r.outcome == OptimizeResult::Outcome::ok ? "success" : "failure";
  if (r.outcome != OptimizeResult::Outcome::ok) j["reason"] = r.reason;
  nlohmann::ordered_json o;
  o["sizing"] = opt.target_length ? "uniform" : opt.adaptive ? "adaptive" : "none";
  o["target_length"] = opt.target_length ? num(*opt.target_length) : nlohmann::ordered_json();
  o["adaptive"] = opt.adaptive ? nlohmann::ordered_json::array({opt.adaptive->first, opt.adaptive->second})
                               : nlohmann::ordered_json();
  o["iterations"] = opt.iterations;
  o["remesh_iterations"] = opt.remesh_iterations;
  o["keep_straight"] = opt.keep_straight;
  o["solver"] = opt.newton ? "newton-composite-majorization" : "ceres-levenberg-marquardt";
  j["options"] = o;
  j["variables"] = {{"vertices_fixed", s.vertices_fixed}, {"vertices_free", s.vertices_free},
                    {"vertices_on_curve", s.vertices_on_curve}, {"vertices_on_side", s.vertices_on_side},
                    {"edges_curve", s.edges_curve}, {"edges_linear", s.edges_linear}, {"edges_free", s.edges_free},
                    {"scalars", s.variables}};
  const GeometricStats& g = s.geometric;
  j["geometric"] = {{"iterations", g.iterations},
                    {"rounds", g.rounds},
                    {"frozen_elements", g.frozen_elements},
                    {"steps_accepted", g.accepted_steps},
                    {"steps_refused_irregular", g.rejected_irregular},
                    {"steps_refused_no_decrease", g.rejected_other},
                    {"objective_before", num(g.objective_before)},
                    {"objective_after", num(g.objective_after)},
                    {"termination", g.termination},
                    {"certified_elements", g.certify.calls - g.certify.refused},
                    {"refused_elements", g.certify.refused},
                    {"certificates_by_filter", g.certify.filter_decided},
                    {"certificates_exact", g.certify.exact_decided},
                    {"fast_path_fallbacks", {g.certify.enclosure_undecided, g.certify.interval_filter_undecided}}};
  auto ops = [](const OperatorCounts& c) {
    return nlohmann::ordered_json{{"done", c.done},
                                  {"refused_irregular", c.refused_irregular},
                                  {"refused_e_limit", c.refused_limit},
                                  {"refused_topology", c.refused_topology}};
  };
  const RemeshStats& rs = s.remesh;
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (const RemeshIteration& it : rs.iterations)
    per.push_back({{"elements", it.elements}, {"e_limit", num(it.e_limit)}, {"e_thres", num(it.e_thres)},
                   {"split", ops(it.split)}, {"collapse", ops(it.collapse)}, {"flip", ops(it.flip)},
                   {"ms_combinatorial", it.ms_combinatorial}, {"ms_geometric", it.ms_geometric}});
  j["combinatorial"] = {{"ran", s.remeshed},
                        {"iterations", rs.iterations.size()},
                        {"e_limit_start", num(rs.e_limit_start)},
                        {"certified_new_elements", rs.certify.calls - rs.certify.refused},
                        {"refused_new_elements", rs.certify.refused},
                        {"per_iteration", per}};
  j["operations"] = {{"split", ops(rs.split)}, {"collapse", ops(rs.collapse)}, {"flip", ops(rs.flip)}};
  j["quality_before"] = quality_json(s.before);
  j["quality_after"] = quality_json(s.after);
  j["ms"] = {{"model", s.ms_model},     {"certify_input", s.ms_certify_input}, {"geometric", s.ms_geometric},
             {"combinatorial", s.ms_combinatorial},
             {"output", s.ms_output},   {"quality", s.ms_quality},             {"total", s.ms_total}};
  return j.dump(1) + "\n";
}

}  // namespace bguard::opt
