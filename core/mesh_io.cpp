#include "core/mesh_io.hpp"

#include <functional>

#include "core/file_io.hpp"
#include "core/json_number.hpp"

namespace bguard {

using nlohmann::json;

namespace {

void put(std::string& out, const Rational& q) { append_number(out, q, false); }
void put(std::string& out, double v) { append_number(out, v); }

template <class FT>
void put_point(std::string& out, const Vec2<FT>& p) {
  out += '[';
  put(out, p.x);
  out += ", ";
  put(out, p.y);
  out += ']';
}

/// Appends the JSON text to `out`; at element boundaries calls `flush(out)`,
/// which may write `out` somewhere and clear it (streamed output).
template <class FT>
void to_json(const Mesh<FT>& m, const std::string& meta, const char* numbers, std::string& out,
             const std::function<void(std::string&)>& flush) {
  out += "{\"format\": \"bguard-mesh\", \"version\": 1, \"degree\": " + std::to_string(m.degree);
  out += ",\n \"numbers\": \"";
  out += numbers;
  out += "\",\n \"domain\": {\"mode\": \"";
  out += to_string(m.domain);
  out += '"';
  if (m.domain == DomainMode::bbox) {
    out += ", \"rectangle\": [";
    put_point(out, m.rectangle[0]);
    out += ", ";
    put_point(out, m.rectangle[1]);
    out += ']';
  }
  out += "},\n";
  if (!meta.empty()) out += " \"meta\": " + meta + ",\n";
  out += " \"vertices\": [";
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    out += i ? ",\n  " : "\n  ";
    put_point(out, m.vertices[i]);
    flush(out);
  }
  out += "],\n \"triangles\": [";
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    out += t ? ",\n  [" : "\n  [";
    out += std::to_string(m.triangles[t][0]) + ", " + std::to_string(m.triangles[t][1]) + ", " +
           std::to_string(m.triangles[t][2]) + ']';
  }
  const std::size_t per = m.points_per_triangle();
  out += "],\n \"control_points\": [";
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    out += t ? ",\n  [" : "\n  [";
    for (std::size_t i = 0; i < per; ++i) {
      if (i) out += ", ";
      put_point(out, m.control_points[t * per + i]);
    }
    out += ']';
    flush(out);
  }
  out += ']';
  if (!m.weights.empty()) {
    out += ",\n \"weights\": [";
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      out += t ? ",\n  [" : "\n  [";
      for (std::size_t i = 0; i < per; ++i) {
        if (i) out += ", ";
        put(out, m.weights[t * per + i]);
      }
      out += ']';
      flush(out);
    }
    out += ']';
  }
  if (!m.curved.empty()) {
    out += ",\n \"curved\": [";
    for (std::size_t t = 0; t < m.curved.size(); ++t) {
      if (t) out += ", ";
      out += m.curved[t] ? '1' : '0';
    }
    out += ']';
  }
  out += ",\n \"curve_edges\": [";
  const bool doubles = std::is_same_v<FT, double>;
  for (std::size_t e = 0; e < m.curve_edges.size(); ++e) {
    const CurveEdge& c = m.curve_edges[e];
    out += e ? ",\n  " : "\n  ";
    out += "{\"triangle\": " + std::to_string(c.triangle) + ", \"edge\": " + std::to_string(c.edge) +
           ", \"curve\": " + std::to_string(c.curve) + ", \"t0\": ";
    append_number(out, c.t0, doubles);
    out += ", \"t1\": ";
    append_number(out, c.t1, doubles);
    out += '}';
    flush(out);
  }
  out += "]}\n";
}

template <class FT>
std::string to_json_string(const Mesh<FT>& m, const std::string& meta, const char* numbers) {
  std::string out;
  out.reserve(64 + m.control_points.size() * 48);
  to_json(m, meta, numbers, out, [](std::string&) {});
  return out;
}

template <class FT>
void write_mesh_streamed(const std::string& path, const Mesh<FT>& m, const std::string& meta, const char* numbers) {
  write_file_atomically(path, [&](std::ostream& os) {
    std::string buf;
    buf.reserve(std::size_t(1) << 21);
    auto flush = [&](std::string& b) {
      if (b.size() < (std::size_t(1) << 20)) return;
      os.write(b.data(), std::streamsize(b.size()));
      if (!os) throw IoError(path + ": write failed");
      b.clear();
    };
    to_json(m, meta, numbers, buf, flush);
    os.write(buf.data(), std::streamsize(buf.size()));
  });
}

struct MeshReader {
  const std::string& source;
  [[noreturn]] void fail(const std::string& why) const { throw InputError(source, -1, "", why); }
  Rational number(const json& v, const std::string& what) const {
    std::string why;
    auto q = json_to_rational(v, &why);
    if (!q) fail(what + ": " + why);
    return *q;
  }
  Vec2<Rational> point(const json& v, const std::string& what) const {
    if (!v.is_array() || v.size() != 2) fail(what + ": expected [x, y]");
    return {number(v[0], what), number(v[1], what)};
  }
  const json& array(const json& doc, const char* key) const {
    if (!doc.contains(key) || !doc[key].is_array()) fail(std::string("missing array \"") + key + "\"");
    return doc[key];
  }
  std::int64_t integer(const json& v, const std::string& what) const {
    if (!v.is_number_integer()) fail(what + ": expected an integer");
    return v.get<std::int64_t>();
  }
};

}  // namespace

std::string mesh_to_json(const Mesh<Rational>& m, const std::string& meta) { return to_json_string(m, meta, "exact"); }
std::string mesh_to_json(const Mesh<double>& m, const std::string& meta) { return to_json_string(m, meta, "double"); }
void write_mesh(const std::string& path, const Mesh<Rational>& m, const std::string& meta) {
  write_mesh_streamed(path, m, meta, "exact");
}
void write_mesh(const std::string& path, const Mesh<double>& m, const std::string& meta) {
  write_mesh_streamed(path, m, meta, "double");
}

Mesh<Rational> parse_mesh(const std::string& text, const std::string& source) {
  MeshReader r{source};
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    r.fail(std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object() || doc.value("format", "") != "bguard-mesh") r.fail("not a bguard-mesh document");
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() != 1)
    r.fail("unsupported bguard-mesh version (this build reads version 1)");
  Mesh<Rational> m;
  m.degree = int(r.integer(doc.value("degree", json()), "degree"));
  if (m.degree < 1) r.fail("degree must be >= 1");
  if (doc.contains("domain") && doc["domain"].is_object()) {
    const auto mode = parse_domain_mode(doc["domain"].value("mode", "bbox"));
    if (!mode || *mode == DomainMode::auto_detect) r.fail("domain.mode must be closed or bbox");
    m.domain = *mode;
    if (m.domain == DomainMode::bbox) {
      const json& rect = r.array(doc["domain"], "rectangle");
      if (rect.size() != 2) r.fail("domain.rectangle must be [[xmin, ymin], [xmax, ymax]]");
      m.rectangle = {r.point(rect[0], "rectangle"), r.point(rect[1], "rectangle")};
    }
  }
  for (const json& v : r.array(doc, "vertices")) m.vertices.push_back(r.point(v, "vertex"));
  const std::int64_t nv = std::int64_t(m.vertices.size());
  for (const json& t : r.array(doc, "triangles")) {
    if (!t.is_array() || t.size() != 3) r.fail("triangle: expected [a, b, c]");
    std::array<std::int64_t, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      tri[c] = r.integer(t[c], "triangle corner");
      if (tri[c] < 0 || tri[c] >= nv) r.fail("triangle corner " + std::to_string(tri[c]) + " is not a vertex id");
    }
    m.triangles.push_back(tri);
  }
  const std::size_t per = m.points_per_triangle();
  const json& cps = r.array(doc, "control_points");
  if (cps.size() != m.triangles.size()) r.fail("control_points must have one entry per triangle");
  m.control_points.reserve(per * cps.size());
  for (std::size_t t = 0; t < cps.size(); ++t) {
    if (!cps[t].is_array() || cps[t].size() != per)
      r.fail("control_points[" + std::to_string(t) + "] must have " + std::to_string(per) + " points");
    for (const json& p : cps[t]) m.control_points.push_back(r.point(p, "control point"));
  }
  if (doc.contains("weights")) {
    const json& ws = r.array(doc, "weights");
    if (ws.size() != m.triangles.size()) r.fail("weights must have one entry per triangle");
    for (std::size_t t = 0; t < ws.size(); ++t) {
      if (!ws[t].is_array() || ws[t].size() != per)
        r.fail("weights[" + std::to_string(t) + "] must have " + std::to_string(per) + " numbers");
      for (const json& w : ws[t]) m.weights.push_back(r.number(w, "weight"));
    }
  }
  if (doc.contains("curved")) {
    for (const json& c : r.array(doc, "curved")) m.curved.push_back(std::uint8_t(r.integer(c, "curved") != 0));
    if (m.curved.size() != m.triangles.size()) r.fail("curved must have one entry per triangle");
  }
  for (const json& e : r.array(doc, "curve_edges")) {
    if (!e.is_object()) r.fail("curve_edges: expected objects");
    CurveEdge c;
    c.triangle = r.integer(e.value("triangle", json()), "curve_edges.triangle");
    c.edge = int(r.integer(e.value("edge", json()), "curve_edges.edge"));
    c.curve = r.integer(e.value("curve", json()), "curve_edges.curve");
    if (c.triangle < 0 || c.triangle >= std::int64_t(m.triangles.size()) || c.edge < 0 || c.edge > 2 || c.curve < 0)
      r.fail("curve_edges entry out of range");
    c.t0 = r.number(e.value("t0", json()), "curve_edges.t0");
    c.t1 = r.number(e.value("t1", json()), "curve_edges.t1");
    m.curve_edges.push_back(std::move(c));
  }
  return m;
}

Mesh<Rational> read_mesh(const std::string& path) {
  const std::string text = read_file(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path, -1, "", "empty file");
  return parse_mesh(text, path);
}

}  // namespace bguard
