#include "cli/verify_msh.hpp"

#include "cli/args.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>

#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "io/import_msh.hpp"

namespace bguard::cli {

namespace {

const std::string kNoCurves =
    "an msh file carries no input curves (which curve an edge lies on, and the domain), so only the "
    "regularity of each element and the continuity of shared edges are checked";

/// The exact map of triangle t at barycentric point b (de Casteljau on the
/// control points, one coordinate at a time).
Vec2<Rational> map_at(const Mesh<Rational>& m, std::size_t t, const std::array<Rational, 3>& b) {
  const std::size_t per = m.points_per_triangle();
  std::vector<Rational> xs(per), ys(per);
  for (std::size_t q = 0; q < per; ++q) {
    xs[q] = m.control_points[t * per + q].x;
    ys[q] = m.control_points[t * per + q].y;
  }
  return {verify::evaluate_bernstein(xs, m.degree, b[0], b[1], b[2]),
          verify::evaluate_bernstein(ys, m.degree, b[0], b[1], b[2])};
}

std::string exact_and_double(const Rational& q) {
  std::string s = rational_to_string(q);
  char buf[64];
  if (s.size() > 40) {
    std::snprintf(buf, sizeof buf, "%.17g", q.get_d());
    return std::string("~") + buf;
  }
  if (sgn(q.get_den() - 1) == 0) return s;
  std::snprintf(buf, sizeof buf, " (%.6g)", q.get_d());
  return s + buf;
}

nlohmann::json num(double v) {
  if (std::isfinite(v)) return v;
  return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
}

}  // namespace

int run_verify_msh(const std::string& path, const std::string& report_path, const verify::VerifyOptions& opt) {
  io::MshImport in;
  if (const auto code = exit_on_file_errors("bguard verify", [&] { in = io::read_msh(path); }, "invalid input: "))
    return *code;
  const Mesh<Rational>& mesh = in.mesh;
  const verify::VerifyReport rep = verify::verify_regularity(mesh, opt, "not applicable: " + kNoCurves);
  std::map<int, std::size_t> orders;
  for (const int o : in.element_orders) ++orders[o];
  std::string order_list;
  for (const auto& [o, c] : orders)
    order_list += (order_list.empty() ? "" : ", ") + std::to_string(c) + " of order " + std::to_string(o);

  // One line per element (stdout): the verdict, with the certified lower
  // bound of det J (regular) or a point where det J <= 0 (irregular).
  // (u, v) are gmsh's reference coordinates; det J is d(x, y)/d(u, v).
  std::vector<Vec2<Rational>> witness_points(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const verify::ElementReport& e = rep.elements[t];
    std::string line = "element " + std::to_string(in.element_tags[t]) + " (order " +
                       std::to_string(in.element_orders[t]) + "): ";
    char buf[160];
    if (e.status == verify::ElementStatus::certified_regular) {
      std::snprintf(buf, sizeof buf, "regular, det J >= %.6g (certified lower bound)", e.lower_bound);
      line += buf;
    } else if (e.status == verify::ElementStatus::certified_irregular) {
      line += "IRREGULAR";
      if (e.has_witness) {
        witness_points[t] = map_at(mesh, t, e.witness);
        std::snprintf(buf, sizeof buf, ", x = (%.17g, %.17g)", witness_points[t].x.get_d(), witness_points[t].y.get_d());
        line += ", det J = " + exact_and_double(e.witness_value) + " <= 0 at (u, v) = (" +
                exact_and_double(e.witness[1]) + ", " + exact_and_double(e.witness[2]) + ")" + buf;
      } else {
        line += ", det J <= 0 at a corner";
      }
    } else {
      std::snprintf(buf, sizeof buf, "UNDECIDED after %zu subdivisions, det J >= %.6g", e.subdivisions, e.lower_bound);
      line += buf;
    }
    std::printf("%s\n", line.c_str());
  }
  std::fprintf(stderr,
               "bguard verify %s: gmsh MSH %s, %zu nodes, %zu triangles (%s; %zu line and %zu point elements "
               "skipped)\n  regularity and continuity only: %s\n"
               "  (\"triangle k\" below is the k-th triangle of the file, 0-based; the lines above name element tags)\n",
               path.c_str(), in.version.c_str(), in.nodes, mesh.triangles.size(), order_list.c_str(), in.skipped_lines,
               in.skipped_points, kNoCurves.c_str());
  std::fprintf(stderr, "%s", rep.summary().c_str());

  if (!report_path.empty()) {
    nlohmann::json j = nlohmann::json::parse(rep.to_json());
    j["input"] = {{"format", "msh"},
                  {"version", in.version},
                  {"file", path},
                  {"nodes", in.nodes},
                  {"triangles", mesh.triangles.size()},
                  {"degree", mesh.degree},
                  {"skipped_line_elements", in.skipped_lines},
                  {"skipped_point_elements", in.skipped_points},
                  {"checked", "regularity and continuity only; " + kNoCurves}};
    auto& es = j["elements"];
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      auto& je = es[t];
      je["msh_element"] = in.element_tags[t];
      je["order"] = in.element_orders[t];
      const verify::ElementReport& e = rep.elements[t];
      if (e.has_witness) {
        je["witness"]["uv"] = {rational_to_string(e.witness[1]), rational_to_string(e.witness[2])};
        je["witness"]["uv_double"] = {num(e.witness[1].get_d()), num(e.witness[2].get_d())};
        je["witness"]["point"] = {num(witness_points[t].x.get_d()), num(witness_points[t].y.get_d())};
      }
    }
    try {
      write_file_atomically(report_path, j.dump(1) + "\n");
    } catch (const IoError& e) {
      std::fprintf(stderr, "bguard verify: %s\n", e.what());
      return kExitIo;
    }
  }
  return rep.certified() ? kExitOk : kExitInvalidMesh;
}

}  // namespace bguard::cli
