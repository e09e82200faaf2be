// gmsh MSH 4.1 (ASCII) writer: Lagrange triangles and lines of the mesh's
// order whose nodes are the Bezier map's values at gmsh's reference nodes
// (docs/formats.md, "Export: gmsh MSH 4.1").
#include <algorithm>
#include <limits>
#include <map>
#include <ostream>

#include "core/file_io.hpp"
#include "io/export.hpp"

namespace bguard::io {

namespace {

constexpr int kSurfaceTag = 1;

struct Entity {
  int tag = 0;
  std::vector<int> physical;
  std::vector<std::size_t> lines;  ///< indices into the line list
  double box[4] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void include(const Vec2<double>& p) {
    box[0] = std::min(box[0], p.x);
    box[1] = std::min(box[1], p.y);
    box[2] = std::max(box[2], p.x);
    box[3] = std::max(box[3], p.y);
  }
};


std::string quoted(const std::string& s) { return '"' + s + '"'; }

}  // namespace

ExportSummary export_msh(const std::string& path, const Mesh<Rational>& m, const ExportOptions& opt) {
  ExportSummary sum;
  sum.format = "msh";
  sum.degree = m.degree;
  const int n = m.degree;
  if (gmsh_triangle_type(n) == 0)
    throw InputError(opt.source, -1, "",
                     "degree " + std::to_string(n) + ": gmsh has Lagrange triangles of order 1 to " +
                         std::to_string(kMaxGmshOrder) + " only (MSH types 2 ... 46); export --to vtu instead");
  check_exportable(m, opt.source, opt.curves);
  const NodeNumbering nn = number_nodes(m);
  const std::vector<LineElement> lines = collect_lines(m, nn);
  const std::vector<Vec2<double>> xy = lagrange_node_values(m, nn, opt, "gmsh MSH", sum);
  const std::size_t L = nn.layout.size(), T = m.triangles.size();

  // Physical groups (docs/formats.md): surface "domain"; per curve c the
  // tag c+1; then one per role that occurs and "mesh_boundary".
  std::int64_t curve_count = opt.curves ? std::int64_t(opt.curves->curves.size()) : 0;
  for (const CurveEdge& ce : m.curve_edges) curve_count = std::max(curve_count, ce.curve + 1);
  const int role_base = int(curve_count);
  auto role_of = [&](std::int64_t c) -> int {  // 0, 1, 2 or -1 (unknown)
    if (!opt.curves || c < 0) return -1;
    return int(opt.curves->curves[std::size_t(c)].role);
  };
  const char* role_names[3] = {"boundary", "interface", "feature"};
  std::map<int, std::string> physical1;  // tag -> name
  std::map<std::int64_t, Entity> curve_entities;  // curve (-1: mesh boundary) -> entity
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::int64_t c = lines[k].curve;
    Entity& ent = curve_entities[c];
    if (ent.lines.empty()) {
      if (c >= 0) {
        ent.tag = int(c) + 1;
        ent.physical.push_back(int(c) + 1);
        physical1[int(c) + 1] = curve_group_name(c, opt.curves);
        const int r = role_of(c);
        if (r >= 0) {
          ent.physical.push_back(role_base + 1 + r);
          physical1[role_base + 1 + r] = role_names[r];
        }
      } else {
        ent.tag = role_base + 1;
        ent.physical.push_back(role_base + 4);
        physical1[role_base + 4] = "mesh_boundary";
      }
    }
    ent.lines.push_back(k);
  }

  // Curve entities in order of their curve, the mesh boundary last.
  std::vector<Entity*> order;
  for (auto& [c, ent] : curve_entities)
    if (c >= 0) order.push_back(&ent);
  if (curve_entities.count(-1)) order.push_back(&curve_entities[-1]);

  // Node classification: a node on a line element belongs to the first such
  // curve entity (gmsh's convention of the lowest-dimensional entity), others
  // to the surface.
  const std::size_t N = nn.node_count();
  std::vector<int> node_entity(N, 0);  // 0: surface, else curve entity tag
  auto line_nodes = [&](const LineElement& le) {
    std::vector<std::int64_t> ids;
    const std::size_t base = std::size_t(le.triangle) * L;
    ids.push_back(nn.element_nodes[base + std::size_t(le.edge)]);
    ids.push_back(nn.element_nodes[base + std::size_t((le.edge + 1) % 3)]);
    for (int k = 0; k + 1 < n; ++k) ids.push_back(nn.element_nodes[base + layout_edge_node(n, le.edge, k)]);
    return ids;
  };
  for (Entity* ent : order)
    for (std::size_t k : ent->lines)
      for (std::int64_t g : line_nodes(lines[k])) {
        ent->include(xy[std::size_t(g)]);
        if (!node_entity[std::size_t(g)]) node_entity[std::size_t(g)] = ent->tag;
      }
  Entity surface;
  surface.tag = kSurfaceTag;
  surface.physical.push_back(1);
  for (const auto& p : xy) surface.include(p);
  if (xy.empty()) surface.include({0, 0});

  sum.nodes = N;
  sum.triangles = T;
  sum.lines = lines.size();
  sum.groups.push_back("2 1 domain");
  for (const auto& [tag, name] : physical1) sum.groups.push_back("1 " + std::to_string(tag) + " " + name);

  write_file_atomically(path, [&](std::ostream& os) {
    os << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    os << "$PhysicalNames\n" << 1 + physical1.size() << "\n2 1 " << quoted("domain") << "\n";
    for (const auto& [tag, name] : physical1) os << "1 " << tag << ' ' << quoted(name) << '\n';
    os << "$EndPhysicalNames\n";

    os << "$Entities\n0 " << curve_entities.size() << " 1 0\n";
    auto put_entity = [&](const Entity& e, const char* bounding) {
      os << e.tag << ' ' << number_text(e.box[0]) << ' ' << number_text(e.box[1]) << " 0 " << number_text(e.box[2]) << ' ' << number_text(e.box[3])
         << " 0 " << e.physical.size();
      for (int p : e.physical) os << ' ' << p;
      os << ' ' << bounding << '\n';
    };
    for (const Entity* ent : order) put_entity(*ent, "0");
    put_entity(surface, "0");
    os << "$EndEntities\n";

    // Nodes, one block per entity: curves first, then the surface.
    std::map<int, std::vector<std::size_t>> by_entity;  // entity tag (0: surface) -> nodes
    for (std::size_t g = 0; g < N; ++g) by_entity[node_entity[g]].push_back(g);
    std::vector<std::pair<int, const std::vector<std::size_t>*>> blocks;
    for (const Entity* ent : order)
      if (by_entity.count(ent->tag)) blocks.emplace_back(ent->tag, &by_entity[ent->tag]);
    if (by_entity.count(0)) blocks.emplace_back(0, &by_entity[0]);
    os << "$Nodes\n" << blocks.size() << ' ' << N << ' ' << (N ? 1 : 0) << ' ' << N << '\n';
    for (const auto& [tag, idp] : blocks) {
      const std::vector<std::size_t>& ids = *idp;
      if (tag) os << "1 " << tag << " 0 " << ids.size() << '\n';
      else os << "2 " << kSurfaceTag << " 0 " << ids.size() << '\n';
      for (std::size_t g : ids) os << g + 1 << '\n';
      for (std::size_t g : ids) os << number_text(xy[g].x) << ' ' << number_text(xy[g].y) << " 0\n";
      if (!os) throw IoError(path + ": write failed");
    }
    os << "$EndNodes\n";

    // Elements: triangles keep their mesh index (tag t+1), lines follow.
    const std::size_t E = T + lines.size();
    os << "$Elements\n" << curve_entities.size() + 1 << ' ' << E << ' ' << (E ? 1 : 0) << ' ' << E << '\n';
    std::size_t tag = T;
    for (const Entity* ent : order) {
      os << "1 " << ent->tag << ' ' << gmsh_line_type(n) << ' ' << ent->lines.size() << '\n';
      for (std::size_t k : ent->lines) {
        os << ++tag;
        for (std::int64_t g : line_nodes(lines[k])) os << ' ' << g + 1;
        os << '\n';
      }
    }
    os << "2 " << kSurfaceTag << ' ' << gmsh_triangle_type(n) << ' ' << T << '\n';
    for (std::size_t t = 0; t < T; ++t) {
      os << t + 1;
      for (std::size_t s = 0; s < L; ++s) os << ' ' << nn.element_nodes[t * L + s] + 1;
      os << '\n';
      if (!os) throw IoError(path + ": write failed");
    }
    os << "$EndElements\n";
  });
  return sum;
}

}  // namespace bguard::io
