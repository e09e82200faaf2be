// `bguard gen --stats DIR`: distribution statistics of a generated set.
// Informative only (double arithmetic, sampling): the proofs are in the
// generator. Corner classification is exact: a joint of two curve ends is
// smooth (no corner) iff their outgoing tangent directions are exactly
// opposite (cross = 0, dot < 0) in rational arithmetic.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/curve_io.hpp"
#include "core/file_io.hpp"
#include "datasets_gen/datasets.hpp"

namespace bguard::gen {

namespace {

struct Acc {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  std::string summary(int prec = 3) const {
    if (v.empty()) return "-";
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    double sum = 0;
    for (double x : s) sum += x;
    char buf[160];
    std::snprintf(buf, sizeof buf, "min %.*g  median %.*g  mean %.*g  max %.*g", prec, s.front(), prec, s[s.size() / 2], prec,
                  sum / double(s.size()), prec, s.back());
    return buf;
  }
};

using V = Vec2<Rational>;

V outgoing(const InputCurve& c, int end) {
  // Direction of the curve leaving its endpoint: the first non-zero control
  // vector from that end (weights do not change directions at the ends).
  const auto& p = c.poles;
  const std::size_t n = p.size() - 1;
  for (std::size_t k = 1; k <= n; ++k) {
    const V d = end == 0 ? V(p[k] - p[0]) : V(p[n - k] - p[n]);
    if (d.x != 0 || d.y != 0) return d;
  }
  return {0, 0};
}

double angle_deg(const V& a, const V& b) {
  const double ax = a.x.get_d(), ay = a.y.get_d(), bx = b.x.get_d(), by = b.y.get_d();
  return std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by) * 180.0 / 3.14159265358979323846;
}

std::vector<std::pair<double, double>> sample(const InputCurve& c, int m) {
  const std::size_t n = c.poles.size();
  std::vector<std::pair<double, double>> out;
  std::vector<double> x(n), y(n), w(n);
  for (int s = 0; s <= m; ++s) {
    const double t = double(s) / m;
    for (std::size_t i = 0; i < n; ++i) {
      w[i] = c.weights.empty() ? 1.0 : c.weights[i].get_d();
      x[i] = c.poles[i].x.get_d() * w[i];
      y[i] = c.poles[i].y.get_d() * w[i];
    }
    for (std::size_t r = n - 1; r > 0; --r)
      for (std::size_t i = 0; i < r; ++i) {
        x[i] = (1 - t) * x[i] + t * x[i + 1];
        y[i] = (1 - t) * y[i] + t * y[i + 1];
        w[i] = (1 - t) * w[i] + t * w[i + 1];
      }
    out.push_back({x[0] / w[0], y[0] / w[0]});
  }
  return out;
}

double seg_point(std::pair<double, double> p, std::pair<double, double> a, std::pair<double, double> b) {
  const double dx = b.first - a.first, dy = b.second - a.second;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.first - a.first) * dx + (p.second - a.second) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.first + t * dx - p.first, ey = a.second + t * dy - p.second;
  return std::sqrt(ex * ex + ey * ey);
}

struct SetStats {
  Acc curves, corners_per_instance, corner_angles, branch_angles, min_dist_rel, rejections;
  std::map<std::size_t, std::size_t> degrees, valence;
  std::size_t instances = 0, with_corners = 0, rational_instances = 0;
  double wmin = HUGE_VAL, wmax = -HUGE_VAL;
  std::map<std::string, std::size_t> domains;
};

void add_instance(SetStats& S, const CurveSet& set) {
  ++S.instances;
  S.curves.add(double(set.curves.size()));
  S.domains[to_string(set.domain)]++;
  bool rational = false;
  for (const auto& c : set.curves) {
    S.degrees[c.degree()]++;
    if (!c.is_polynomial()) {
      rational = true;
      for (const auto& w : c.weights) {
        S.wmin = std::min(S.wmin, w.get_d());
        S.wmax = std::max(S.wmax, w.get_d());
      }
    }
  }
  if (rational) ++S.rational_instances;
  // Vertices: exact endpoint coincidences.
  std::map<std::pair<Rational, Rational>, std::vector<std::pair<std::size_t, int>>> verts;
  for (std::size_t i = 0; i < set.curves.size(); ++i)
    for (int e = 0; e < 2; ++e) {
      const V& p = e ? set.curves[i].poles.back() : set.curves[i].poles.front();
      verts[{p.x, p.y}].push_back({i, e});
    }
  std::size_t corners = 0;
  for (const auto& [pt, ends] : verts) {
    S.valence[ends.size()]++;
    if (ends.size() == 2) {
      const V a = outgoing(set.curves[ends[0].first], ends[0].second);
      const V b = outgoing(set.curves[ends[1].first], ends[1].second);
      const Rational cr = a.x * b.y - a.y * b.x, dt = a.x * b.x + a.y * b.y;
      if (!(cr == 0 && dt < 0)) {
        ++corners;
        S.corner_angles.add(angle_deg(a, b));
      }
    } else if (ends.size() >= 3) {
      double mn = 180;
      for (std::size_t x = 0; x < ends.size(); ++x)
        for (std::size_t y = x + 1; y < ends.size(); ++y)
          mn = std::min(mn, angle_deg(outgoing(set.curves[ends[x].first], ends[x].second),
                                      outgoing(set.curves[ends[y].first], ends[y].second)));
      S.branch_angles.add(mn);
    }
  }
  S.corners_per_instance.add(double(corners));
  if (corners) ++S.with_corners;
  // Minimum distance between curves that share no endpoint (sampled).
  const std::size_t N = set.curves.size();
  std::vector<std::vector<std::pair<double, double>>> poly(N);
  std::vector<std::array<double, 4>> box(N);
  double bb[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t i = 0; i < N; ++i) {
    poly[i] = sample(set.curves[i], 24);
    box[i] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (auto [x, y] : poly[i]) {
      box[i] = {std::min(box[i][0], x), std::min(box[i][1], y), std::max(box[i][2], x), std::max(box[i][3], y)};
    }
    bb[0] = std::min(bb[0], box[i][0]);
    bb[1] = std::min(bb[1], box[i][1]);
    bb[2] = std::max(bb[2], box[i][2]);
    bb[3] = std::max(bb[3], box[i][3]);
  }
  auto adjacent = [&](std::size_t i, std::size_t j) {
    const auto& a = set.curves[i].poles;
    const auto& b = set.curves[j].poles;
    return a.front() == b.front() || a.front() == b.back() || a.back() == b.front() || a.back() == b.back();
  };
  std::vector<std::size_t> order(N);
  for (std::size_t i = 0; i < N; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return box[a][0] < box[b][0]; });
  double best = HUGE_VAL;
  for (std::size_t a = 0; a < N; ++a)
    for (std::size_t b = a + 1; b < N; ++b) {
      const std::size_t i = order[a], j = order[b];
      if (box[j][0] - box[i][2] > best) break;
      if (box[j][1] - box[i][3] > best || box[i][1] - box[j][3] > best) continue;
      if (adjacent(i, j)) continue;
      for (const auto& p : poly[i])
        for (std::size_t k = 0; k + 1 < poly[j].size(); ++k) best = std::min(best, seg_point(p, poly[j][k], poly[j][k + 1]));
      for (const auto& p : poly[j])
        for (std::size_t k = 0; k + 1 < poly[i].size(); ++k) best = std::min(best, seg_point(p, poly[i][k], poly[i][k + 1]));
    }
  const double size = std::max(bb[2] - bb[0], bb[3] - bb[1]);
  if (best < HUGE_VAL && size > 0) S.min_dist_rel.add(best / size);
}

std::string report(const std::string& dir, const SetStats& S, const nlohmann::json& m) {
  std::ostringstream o;
  o << "== " << dir << ": dataset " << m.value("dataset", std::string("?")) << " (" << m.value("paper", std::string(""))
    << "), generator v" << m.value("generator_version", 0) << ", seed " << m.value("seed", 0ull) << "\n";
  o << "  instances            " << S.instances << "  (domain:";
  for (const auto& [k, v] : S.domains) o << " " << k << " x" << v;
  o << ")\n";
  o << "  curves per instance  " << S.curves.summary(6) << "\n";
  o << "  degrees              ";
  for (const auto& [k, v] : S.degrees) o << "n=" << k << ": " << v << " curves  ";
  o << "\n  vertices by valence  ";
  for (const auto& [k, v] : S.valence) o << k << ": " << v << "  ";
  o << "\n  corners (valence-2 joints that are not tangent-continuous): " << S.with_corners << " of " << S.instances
    << " instances have corners; per instance " << S.corners_per_instance.summary() << "\n";
  o << "  corner angle (deg, between the outgoing tangents; 180 = straight): " << S.corner_angles.summary() << "\n";
  o << "  branch points (valence >= 3), smallest angle there (deg): " << S.branch_angles.summary() << "\n";
  o << "  min distance between non-adjacent curves / instance size (sampled): " << S.min_dist_rel.summary() << "\n";
  if (S.rational_instances) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "[%.6g, %.6g]", S.wmin, S.wmax);
    o << "  weights              " << S.rational_instances << " rational instances, weight range " << buf << "\n";
  } else {
    o << "  weights              polynomial (no weights)\n";
  }
  if (m.contains("totals"))
    o << "  rejections           " << m["totals"].value("rejections", 0) << " failed candidate proofs in total\n";
  return o.str();
}

}  // namespace

std::string dataset_stats(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path mp = fs::path(dir) / "manifest.json";
  if (!fs::exists(mp)) {
    // A directory of sets (e.g. the ABCD group): every sub-directory with a manifest.
    std::vector<fs::path> subs;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory() && fs::exists(e.path() / "manifest.json")) subs.push_back(e.path());
    if (ec) throw IoError("cannot read directory " + dir + ": " + ec.message());
    if (subs.empty()) throw IoError(dir + ": no manifest.json (not a generated dataset)");
    std::sort(subs.begin(), subs.end());
    std::string out;
    for (const auto& s : subs) out += dataset_stats(s.string());
    return out;
  }
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(read_file(mp.string()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(mp.string(), -1, "", std::string("invalid manifest: ") + e.what());
  }
  SetStats S;
  for (const auto& e : m.at("instances")) add_instance(S, read_curves((fs::path(dir) / e.at("file").get<std::string>()).string()));
  return report(dir, S, m);
}

}  // namespace bguard::gen
