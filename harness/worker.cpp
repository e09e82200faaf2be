#include "harness/worker.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <thread>
#include <vector>

#include "backends/pipeline.hpp"
#include "backends/stats_json.hpp"
#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/mesh_io.hpp"
#include "harness/tasks.hpp"
#include "optimize/pipeline_stage.hpp"
#include "verify/conformance.hpp"
#include "verify/verify_mesh.hpp"

namespace bguard::harness {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// JSON-safe double: NaN/inf become null (JSON has neither).
nlohmann::ordered_json num(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t i = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(i), v.end());
  return v[i];
}

nlohmann::ordered_json summary(const std::vector<double>& v) {
  nlohmann::ordered_json s;
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s["min"] = num(*std::min_element(v.begin(), v.end()));
  s["p01"] = num(quantile(v, 0.01));
  s["median"] = num(quantile(v, 0.5));
  s["mean"] = num(sum / double(v.size()));
  s["p99"] = num(quantile(v, 0.99));
  s["max"] = num(*std::max_element(v.begin(), v.end()));
  return s;
}

std::string step_key(Step s) { return step_name(s); }

nlohmann::ordered_json base_row(const std::string& dataset, const std::string& instance, const std::string& file,
                                const Variant& v) {
  nlohmann::ordered_json r;
  r["format"] = "bguard-run";
  r["version"] = kRowVersion;
  r["key"] = variant_key(dataset, instance, v);
  r["dataset"] = dataset;
  r["instance"] = instance;
  r["file"] = file;
  r["variant"] = v.name();
  r["construction"] = to_string(v.construction);
  r["construction_used"] = nullptr;  // the resolved construction, once the pipeline has run
  r["backend"] = v.backend;
  r["o_point"] = to_string(v.o_point);
  r["step3"] = v.step3.text();
  r["mu"] = v.mu;
  return r;
}

template <class FT>
void fill(nlohmann::ordered_json& row, const WorkerRequest& req, const CurveSet& set, const PipelineResult<FT>& res,
          double ms_read, Clock::time_point t_start) {
  const auto& s = res.stats;
  row["construction_used"] = to_string(res.construction);
  row["outcome"] = res.ok ? "success" : "failure";
  if (res.ok) row["failure"] = nullptr;
  else
    row["failure"] = {{"kind", res.failed_step == Step::input ? "input" : "step"},
                      {"step", step_key(res.failed_step)},
                      {"step_number", int(res.failed_step)},
                      {"reason", res.reason}};
  row["domain"] = to_string(res.domain);
  // The same figures as `bguard mesh --stats` (backends/stats_json.hpp), plus
  // the harness's own: mesh degree, verify and total milliseconds.
  row["ms"] = stats_ms_json(s, ms_read, 0.0);
  row["ms"]["verify"] = 0.0;
  row["ms"]["total"] = 0.0;
  row["counts"] = stats_counts_json(s);
  row["counts"]["input_curves"] = set.curves.size();
  row["counts"]["degree"] = res.ok ? res.mesh.degree : 0;
  row["predicates"] = stats_predicates_json(s);
  row["numbers"] = stats_numbers_json(s);
  row["stages"] = stats_stages_json(s);
  nlohmann::ordered_json v;
  if (!res.ok) {
    v["verdict"] = "not_run";
    row["verify"] = v;
    row["ms"]["total"] = ms_since(t_start);
    return;
  }
  const auto tv = Clock::now();
  const Mesh<Rational> exact = exact_copy(res.mesh);
  // A float mesh is held to rounded conformance (its curve edges are the
  // nearest doubles of the input restriction, float_backend.hpp); it is
  // "certified" outright only if its edges are also exactly on the curves
  // (then the exact-mode checks pass as well: same edges, same domain).
  verify::VerifyOptions vo;
  const bool doubles = req.variant.backend == FloatBackend::name;
  if (doubles) vo.conformance = verify::ConformanceMode::rounded;
  const verify::VerifyReport rep = verify::verify_mesh(exact, set, vo);
  const bool strictly_conforming = rep.conforms_exactly;
  row["ms"]["verify"] = ms_since(tv);
  v["verdict"] = rep.certified() ? (strictly_conforming ? "certified" : "certified_rounded") : "not_certified";
  v["conformance_mode"] = verify::to_string(vo.conformance);
  if (!rep.certified()) {
    std::string why;
    for (const auto& c : rep.checks)
      if (!c.passed()) why += (why.empty() ? "" : "; ") + c.name;
    if (rep.irregular + rep.undecided) why += (why.empty() ? "" : "; ") + std::string("det J");
    v["not_certified"] = why;
  }
  v["min_det_lower_bound"] = num(rep.min_lower_bound);
  v["regular"] = rep.regular;
  v["irregular"] = rep.irregular;
  v["undecided"] = rep.undecided;
  v["degenerate_in_double"] = rep.degenerate_in_double;
  std::vector<double> sj, ec;
  sj.reserve(rep.elements.size());
  std::size_t ec_inf = 0, nonpos = 0, below = 0;
  std::vector<std::size_t> hist(std::size_t(-kHistLo * kHistPerDecade), 0);
  for (const auto& e : rep.elements) {
    const double q = e.quality.min_scaled_jacobian;
    sj.push_back(q);
    if (std::isfinite(e.quality.max_conformal_distortion)) ec.push_back(e.quality.max_conformal_distortion);
    else ++ec_inf;
    if (!(q > 0)) { ++nonpos; continue; }
    const double l = std::log10(std::min(q, 1.0));
    const int bin = int(std::floor((l - kHistLo) * kHistPerDecade));
    if (bin < 0) ++below;
    else ++hist[std::size_t(std::min<int>(bin, int(hist.size()) - 1))];
  }
  v["scaled_jacobian"] = summary(sj);
  v["e_conf"] = summary(ec);
  v["e_conf"]["infinite"] = ec_inf;
  v["sj_log_hist"] = {{"lo", kHistLo}, {"per_decade", kHistPerDecade}, {"counts", hist},
                      {"nonpositive", nonpos}, {"below", below}};
  row["verify"] = v;
  row["element_height_over_width"] = height_over_width_summary(curved_height_over_width(exact));
  if (!req.mesh_out.empty()) {
    const auto tw = Clock::now();
    try {
      nlohmann::ordered_json meta = {{"variant", req.variant.name()},
                                           {"construction", to_string(res.construction)},
                                           {"backend", req.variant.backend},
                                           {"o_point", to_string(req.variant.o_point)},
                                           {"mu", req.variant.mu},
                                           {"input", req.file}};
      if (req.variant.step3.refine) meta["step3"] = req.variant.step3.text();
      write_mesh(req.mesh_out, res.mesh, meta.dump());
      nlohmann::json qj;
      qj["format"] = "bguard-quality";
      qj["min_scaled_jacobian"] = nlohmann::json::array();
      for (double q : sj) qj["min_scaled_jacobian"].push_back(std::isfinite(q) ? nlohmann::json(q) : nlohmann::json());
      write_file_atomically(req.mesh_out + ".quality.json", qj.dump() + "\n");
      row["mesh_file"] = req.mesh_out;
    } catch (const IoError& e) {
      row["mesh_error"] = e.what();
    }
    row["ms"]["write"] = ms_since(tw);
  }
  row["ms"]["total"] = ms_since(t_start);
}

}  // namespace

nlohmann::ordered_json failure_row(const std::string& dataset, const std::string& instance, const std::string& file,
                                   const Variant& variant, const std::string& kind, const std::string& reason) {
  auto r = base_row(dataset, instance, file, variant);
  r["outcome"] = "failure";
  r["failure"] = {{"kind", kind}, {"step", nullptr}, {"step_number", nullptr}, {"reason", reason}};
  r["verify"] = {{"verdict", "not_run"}};
  return r;
}

std::vector<double> curved_height_over_width(const Mesh<Rational>& mesh) {
  std::vector<int> base_edge(mesh.triangles.size(), 0);
  for (const auto& ce : mesh.curve_edges)
    if (ce.triangle >= 0 && std::size_t(ce.triangle) < base_edge.size()) base_edge[std::size_t(ce.triangle)] = ce.edge;
  std::vector<double> out;
  for (std::size_t t = 0; t < mesh.triangles.size() && t < mesh.curved.size(); ++t) {
    if (mesh.curved[t] != 1) continue;
    const auto& tri = mesh.triangles[t];
    const int e = base_edge[t];
    const Vec2<double> a = convert<double>(mesh.vertices[std::size_t(tri[std::size_t(e)])]);
    const Vec2<double> b = convert<double>(mesh.vertices[std::size_t(tri[std::size_t((e + 1) % 3)])]);
    const Vec2<double> c = convert<double>(mesh.vertices[std::size_t(tri[std::size_t((e + 2) % 3)])]);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    // distance(c, ab) / |ab| = |cross(b - a, c - a)| / |ab|^2
    const double cross = dx * (c.y - a.y) - dy * (c.x - a.x);
    out.push_back(len2 > 0 ? std::abs(cross) / len2 : std::numeric_limits<double>::infinity());
  }
  return out;
}

nlohmann::ordered_json height_over_width_summary(const std::vector<double>& hw) {
  nlohmann::ordered_json s;
  if (hw.empty()) {
    s["max"] = nullptr;
    s["mean"] = nullptr;
  } else {
    double sum = 0;
    for (double x : hw) sum += x;
    s["max"] = num(*std::max_element(hw.begin(), hw.end()));
    s["mean"] = num(sum / double(hw.size()));
  }
  s["count"] = hw.size();
  return s;
}

void maybe_inject_fault(const std::string& instance) {
  const char* on = std::getenv("BGUARD_TEST_FAULT_INJECTION");
  if (!on || std::strcmp(on, "1") != 0) return;
  if (instance.rfind("fault_segv", 0) == 0) std::raise(SIGSEGV);
  if (instance.rfind("fault_abort", 0) == 0) std::abort();
  if (instance.rfind("fault_hang", 0) == 0)
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  if (instance.rfind("fault_oom", 0) == 0) {
    // Touch every page so that the limit is hit for real, not just reserved.
    std::vector<std::vector<char>> hog;
    for (;;) hog.emplace_back(std::size_t(64) << 20, char(1));
  }
}

nlohmann::ordered_json run_one(const WorkerRequest& req) {
  const auto t_start = Clock::now();
  maybe_inject_fault(req.instance);
  auto row = base_row(req.dataset, req.instance, req.file, req.variant);
  const auto mu = parse_decimal(req.variant.mu);
  if (!mu || *mu <= 0) {
    auto f = failure_row(req.dataset, req.instance, req.file, req.variant, "usage", "mu must be a positive number");
    return f;
  }
  if (!with_backend(req.variant.backend, [](auto) {}))
    return failure_row(req.dataset, req.instance, req.file, req.variant, "usage", "unknown backend");
  CurveSet set;
  try {
    set = read_curves(req.file);
  } catch (const IoError& e) {
    return failure_row(req.dataset, req.instance, req.file, req.variant, "io", e.what());
  } catch (const InputError& e) {
    auto f = failure_row(req.dataset, req.instance, req.file, req.variant, "input", e.what());
    f["failure"]["step"] = step_name(Step::input);
    f["failure"]["step_number"] = 0;
    return f;
  }
  const double ms_read = ms_since(t_start);
  PipelineOptions opt;
  opt.mu = *mu;
  opt.construction = req.variant.construction;
  opt.o_point = req.variant.o_point;
  opt.step3 = req.variant.step3;
  try {
    bguard::opt::OptimizeOptions oo;
    if (!req.optimize.empty()) {
      if (const std::string why = bguard::opt::parse_stage_spec(req.optimize, oo); !why.empty())
        return failure_row(req.dataset, req.instance, req.file, req.variant, "usage", why);
      row["optimize"] = req.optimize;
    }
    with_backend(req.variant.backend, [&](auto b) {
      auto res = run_pipeline<decltype(b)>(set, opt);
      if (!req.optimize.empty()) bguard::opt::run_optimize_stage(res, set, oo);
      fill(row, req, set, res, ms_read, t_start);
    });
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return failure_row(req.dataset, req.instance, req.file, req.variant, "internal", e.what());
  }
  return row;
}

}  // namespace bguard::harness
