#include "io/import_msh.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "io/node_layout.hpp"

namespace bguard::io {

namespace {

/// gmsh's line element types of orders 1..10 (MSH_LIN_2 ... MSH_LIN_11) and the point.
int line_order(int type) {
  for (int n = 1; n <= kMaxGmshOrder; ++n)
    if (gmsh_line_type(n) == type) return n;
  return 0;
}
int triangle_order(int type) {
  for (int n = 1; n <= kMaxGmshOrder; ++n)
    if (gmsh_triangle_type(n) == type) return n;
  return 0;
}
constexpr int kMshPoint = 15;

/// Whitespace-separated tokens with line numbers for messages. Every loop of
/// the parser consumes at least one token per iteration, so a declared count
/// larger than the file's content ends at the end of the file (an error), and
/// memory grows only with what the file holds.
class Lexer {
 public:
  Lexer(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  std::string_view next(const char* what) {
    skip_space();
    if (pos_ >= s_.size()) fail(std::string("unexpected end of file (expected ") + what + ")");
    const std::size_t b = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
    return std::string_view(s_).substr(b, pos_ - b);
  }
  bool at_end() {
    skip_space();
    return pos_ >= s_.size();
  }
  std::size_t line() const { return line_; }

  std::uint64_t unsigned_int(const char* what) {
    const std::string_view t = next(what);
    std::uint64_t v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
      fail(std::string("expected ") + what + " (a non-negative integer), found \"" + shorten(t) + "\"");
    return v;
  }
  long signed_int(const char* what) {
    const std::string_view t = next(what);
    long v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
      fail(std::string("expected ") + what + " (an integer), found \"" + shorten(t) + "\"");
    return v;
  }
  double real(const char* what) {
    const std::string_view t = next(what);
    double v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
      fail(std::string("expected ") + what + " (a finite number), found \"" + shorten(t) + "\"");
    return v;
  }
  void expect(std::string_view tok) {
    const std::string_view t = next(std::string(tok).c_str());
    if (t != tok) fail("expected " + std::string(tok) + ", found \"" + shorten(t) + "\"");
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(name_, -1, "", "line " + std::to_string(line_) + ": " + why);
  }
  static std::string shorten(std::string_view t) {
    return t.size() <= 40 ? std::string(t) : std::string(t.substr(0, 40)) + "...";
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  void skip_space() {
    while (pos_ < s_.size() && is_space(s_[pos_])) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  const std::string& s_;
  std::string name_;
  std::size_t pos_ = 0, line_ = 1;
};

struct Node {
  double x, y, z;
};

struct RawTriangle {
  std::uint64_t tag;
  int order;
  std::size_t line;
  std::vector<std::size_t> nodes;  // indices into the node table, gmsh's order
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& name) : lex_(text, name), name_(name) {}

  MshImport run() {
    bool have_format = false, have_nodes = false, have_elements = false;
    while (!lex_.at_end()) {
      const std::string_view sec = lex_.next("a section");
      if (sec.empty() || sec[0] != '$') lex_.fail("expected a section ($MeshFormat, $Nodes, ...), found \"" + Lexer::shorten(sec) + "\"");
      const std::string name(sec.substr(1));
      if (name == "MeshFormat") {
        if (have_format) lex_.fail("a second $MeshFormat section");
        read_format();
        have_format = true;
      } else if (!have_format) {
        lex_.fail("the file does not start with $MeshFormat: not a gmsh MSH file");
      } else if (name == "Nodes") {
        if (have_nodes) lex_.fail("a second $Nodes section");
        v4_ ? read_nodes_v4() : read_nodes_v2();
        have_nodes = true;
      } else if (name == "Elements") {
        if (have_elements) lex_.fail("a second $Elements section");
        if (!have_nodes) lex_.fail("$Elements before $Nodes");
        v4_ ? read_elements_v4() : read_elements_v2();
        have_elements = true;
      } else if (name.rfind("End", 0) == 0) {
        lex_.fail("\"" + Lexer::shorten(sec) + "\" without its section");
      } else {
        skip_section(name);  // $PhysicalNames, $Entities, $NodeData, ...: not needed for the map
      }
    }
    if (!have_format) throw InputError(name_, -1, "", "empty file: not a gmsh MSH file");
    if (!have_nodes) throw InputError(name_, -1, "", "no $Nodes section");
    if (!have_elements) throw InputError(name_, -1, "", "no $Elements section");
    if (tris_.empty())
      throw InputError(name_, -1, "", "no triangle elements (gmsh types 2, 9, 21, 23, 25, 42-46): nothing to verify");
    return build();
  }

 private:
  void read_format() {
    const std::string_view ver = lex_.next("the format version");
    if (ver == "4.1") {
      v4_ = true;
    } else if (ver == "2" || ver == "2.0" || ver == "2.1" || ver == "2.2") {
      v4_ = false;
    } else {
      lex_.fail("MSH format version " + Lexer::shorten(ver) +
                " is not supported (4.1 and 2.2, ASCII; gmsh writes 4.1 by default, 2.2 with Mesh.MshFileVersion = 2.2)");
    }
    version_ = v4_ ? "4.1" : "2.2";
    const std::uint64_t type = lex_.unsigned_int("the file type");
    if (type != 0) lex_.fail("binary MSH files are not supported: write ASCII (gmsh option Mesh.Binary = 0)");
    lex_.unsigned_int("the data size");
    lex_.expect("$EndMeshFormat");
  }

  void skip_section(const std::string& name) {
    const std::string end = "$End" + name;
    const std::size_t start = lex_.line();
    for (;;) {
      std::string_view t;
      try {
        t = lex_.next(end.c_str());
      } catch (const InputError&) {
        throw InputError(name_, -1, "", "line " + std::to_string(start) + ": section $" + name + " has no " + end);
      }
      if (t == end) return;
    }
  }

  void add_node(std::uint64_t tag, Node p) {
    if (!node_index_.emplace(tag, nodes_.size()).second) lex_.fail("node tag " + std::to_string(tag) + " appears twice");
    nodes_.push_back(p);
  }

  Node read_xyz() {
    Node p;
    p.x = lex_.real("a coordinate");
    p.y = lex_.real("a coordinate");
    p.z = lex_.real("a coordinate");
    return p;
  }

  void read_nodes_v4() {
    const std::uint64_t blocks = lex_.unsigned_int("the number of node blocks");
    const std::uint64_t count = lex_.unsigned_int("the number of nodes");
    lex_.unsigned_int("the smallest node tag");
    lex_.unsigned_int("the largest node tag");
    std::uint64_t seen = 0;
    std::vector<std::uint64_t> tags;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t dim = lex_.unsigned_int("an entity dimension");
      if (dim > 3) lex_.fail("entity dimension " + std::to_string(dim) + " (0..3)");
      lex_.signed_int("an entity tag");
      const std::uint64_t parametric = lex_.unsigned_int("the parametric flag");
      if (parametric > 1) lex_.fail("parametric flag " + std::to_string(parametric) + " (0 or 1)");
      const std::uint64_t in_block = lex_.unsigned_int("the number of nodes in the block");
      tags.clear();
      for (std::uint64_t k = 0; k < in_block; ++k) tags.push_back(lex_.unsigned_int("a node tag"));
      for (std::uint64_t k = 0; k < in_block; ++k) {
        const Node p = read_xyz();
        if (parametric)
          for (std::uint64_t d = 0; d < dim; ++d) lex_.real("a parametric coordinate");
        add_node(tags[k], p);
      }
      seen += in_block;
    }
    if (seen != count)
      lex_.fail("$Nodes declares " + std::to_string(count) + " nodes but its blocks hold " + std::to_string(seen));
    lex_.expect("$EndNodes");
  }

  void read_nodes_v2() {
    const std::uint64_t count = lex_.unsigned_int("the number of nodes");
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t tag = lex_.unsigned_int("a node tag");
      add_node(tag, read_xyz());
    }
    lex_.expect("$EndNodes");
  }

  /// Reads one element's node tags (its tag already read) and keeps triangles.
  void read_element(std::uint64_t tag, int type, std::size_t line) {
    const std::string what = "element " + std::to_string(tag) + " (" + msh_type_name(type) + ")";
    if (!element_tags_.insert(tag).second) lex_.fail("element tag " + std::to_string(tag) + " appears twice");
    int count = 0, order = triangle_order(type);
    if (order) count = int(triangle_point_count(order));
    else if (const int lo = line_order(type)) count = lo + 1;
    else if (type == kMshPoint) count = 1;
    else
      lex_.fail(what + " is not supported: bguard verifies Lagrange triangles (gmsh types 2, 9, 21, 23, 25, 42-46; "
                       "line and point elements are skipped)");
    RawTriangle t{tag, order, line, {}};
    for (int k = 0; k < count; ++k) {
      const std::uint64_t nt = lex_.unsigned_int("a node tag");
      const auto it = node_index_.find(nt);
      if (it == node_index_.end()) lex_.fail(what + ": node tag " + std::to_string(nt) + " is not in $Nodes");
      if (order) t.nodes.push_back(it->second);
    }
    if (order) tris_.push_back(std::move(t));
    else if (type == kMshPoint) ++points_;
    else ++lines_;
  }

  void read_elements_v4() {
    const std::uint64_t blocks = lex_.unsigned_int("the number of element blocks");
    const std::uint64_t count = lex_.unsigned_int("the number of elements");
    lex_.unsigned_int("the smallest element tag");
    lex_.unsigned_int("the largest element tag");
    std::uint64_t seen = 0;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t dim = lex_.unsigned_int("an entity dimension");
      if (dim > 3) lex_.fail("entity dimension " + std::to_string(dim) + " (0..3)");
      lex_.signed_int("an entity tag");
      const long type = lex_.signed_int("an element type");
      const std::uint64_t in_block = lex_.unsigned_int("the number of elements in the block");
      for (std::uint64_t k = 0; k < in_block; ++k) {
        const std::uint64_t tag = lex_.unsigned_int("an element tag");
        read_element(tag, int(type), lex_.line());
      }
      seen += in_block;
    }
    if (seen != count)
      lex_.fail("$Elements declares " + std::to_string(count) + " elements but its blocks hold " + std::to_string(seen));
    lex_.expect("$EndElements");
  }

  void read_elements_v2() {
    const std::uint64_t count = lex_.unsigned_int("the number of elements");
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t tag = lex_.unsigned_int("an element tag");
      const std::size_t line = lex_.line();
      const long type = lex_.signed_int("an element type");
      const std::uint64_t ntags = lex_.unsigned_int("the number of tags");
      for (std::uint64_t j = 0; j < ntags; ++j) lex_.signed_int("an element tag value");
      read_element(tag, int(type), line);
    }
    lex_.expect("$EndElements");
  }

  [[noreturn]] void fail_element(const RawTriangle& t, const std::string& why) const {
    throw InputError(name_, -1, "",
                     "line " + std::to_string(t.line) + ": element " + std::to_string(t.tag) + ": " + why);
  }

  MshImport build() {
    MshImport out;
    out.version = version_;
    out.nodes = nodes_.size();
    out.skipped_lines = lines_;
    out.skipped_points = points_;
    int degree = 1;
    for (const auto& t : tris_) degree = std::max(degree, t.order);
    Mesh<Rational>& m = out.mesh;
    m.degree = degree;
    m.domain = DomainMode::bbox;
    // The plane of the mesh: every triangle node must have the same z (bguard
    // meshes are planar; gmsh writes z = 0 for 2D geometries).
    const double z0 = nodes_[tris_[0].nodes[0]].z;
    std::unordered_map<std::size_t, std::int64_t> vertex_of;  // node index -> vertex id
    std::vector<Vec2<Rational>> x;
    const std::size_t per = triangle_point_count(degree);
    m.control_points.reserve(tris_.size() * per);
    Vec2<Rational> lo, hi;
    bool first = true;
    for (const auto& t : tris_) {
      std::array<std::int64_t, 3> corners{};
      x.resize(t.nodes.size());
      for (std::size_t k = 0; k < t.nodes.size(); ++k) {
        const Node& p = nodes_[t.nodes[k]];
        if (p.z != z0)
          fail_element(t, "node " + std::to_string(k) + " has z = " + double_to_string(p.z) + ", other nodes z = " +
                              double_to_string(z0) + ": bguard verifies planar meshes in a plane z = const");
        x[k] = {rational_from_double(p.x), rational_from_double(p.y)};
      }
      for (int c = 0; c < 3; ++c) {
        const auto [it, added] = vertex_of.emplace(t.nodes[std::size_t(c)], std::int64_t(m.vertices.size()));
        if (added) {
          m.vertices.push_back(x[std::size_t(c)]);
          vertex_node_.push_back(t.nodes[std::size_t(c)]);
        }
        corners[std::size_t(c)] = it->second;
      }
      m.triangles.push_back(corners);
      // Control points of order t.order: P = M X (exact).
      const int n = t.order;
      const std::size_t N = triangle_point_count(n);
      const std::vector<Rational>& M = lagrange_to_bezier(n);
      std::vector<Vec2<Rational>> cp(N);
      Rational term;
      for (std::size_t q = 0; q < N; ++q)
        for (std::size_t k = 0; k < N; ++k) {
          const Rational& f = M[q * N + k];
          if (sgn(f) == 0) continue;
          term = f * x[k].x;
          cp[q].x += term;
          term = f * x[k].y;
          cp[q].y += term;
        }
      // Degree elevation to the mesh's degree (exact; the same map):
      // P'_{IJK} = (I P_{I-1,J,K} + J P_{I,J-1,K} + K P_{I,J,K-1}) / (d+1).
      for (int d = n; d < degree; ++d) {
        std::vector<Vec2<Rational>> up(triangle_point_count(d + 1));
        for (int I = d + 1; I >= 0; --I)
          for (int J = d + 1 - I; J >= 0; --J) {
            const int K = d + 1 - I - J;
            Vec2<Rational> s;
            if (I > 0) s = s + cp[bernstein_index(d, I - 1, J)] * Rational(I);
            if (J > 0) s = s + cp[bernstein_index(d, I, J - 1)] * Rational(J);
            if (K > 0) s = s + cp[bernstein_index(d, I, J)] * Rational(K);
            up[bernstein_index(d + 1, I, J)] = s / Rational(d + 1);
          }
        cp.swap(up);
      }
      // Curved: some control point is not the affine image of its lattice point.
      bool curved = false;
      const Vec2<Rational>& A = cp[bernstein_index(degree, degree, 0)];
      const Vec2<Rational>& B = cp[bernstein_index(degree, 0, degree)];
      const Vec2<Rational>& C = cp[bernstein_index(degree, 0, 0)];
      for (int I = degree; I >= 0 && !curved; --I)
        for (int J = degree - I; J >= 0 && !curved; --J) {
          const Vec2<Rational> lin = (A * Rational(I) + B * Rational(J) + C * Rational(degree - I - J)) / Rational(degree);
          if (lin != cp[bernstein_index(degree, I, J)]) curved = true;
        }
      m.curved.push_back(curved ? 1 : 0);
      for (const auto& p : cp) {
        if (first) { lo = hi = p; first = false; }
        lo.x = std::min(lo.x, p.x); lo.y = std::min(lo.y, p.y);
        hi.x = std::max(hi.x, p.x); hi.y = std::max(hi.y, p.y);
        m.control_points.push_back(p);
      }
      out.element_tags.push_back(t.tag);
      out.element_orders.push_back(t.order);
    }
    m.rectangle = {lo, hi};
    // Node tags of the vertices (one pass over the tag table).
    std::unordered_map<std::size_t, std::uint64_t> tag_of;
    tag_of.reserve(node_index_.size());
    for (const auto& [nt, idx] : node_index_) tag_of.emplace(idx, nt);
    out.vertex_tags.reserve(vertex_node_.size());
    for (const std::size_t v : vertex_node_) out.vertex_tags.push_back(tag_of.at(v));
    return out;
  }

  Lexer lex_;
  std::string name_, version_;
  bool v4_ = true;
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, std::size_t> node_index_;
  std::unordered_set<std::uint64_t> element_tags_;
  std::vector<RawTriangle> tris_;
  std::vector<std::size_t> vertex_node_;
  std::size_t lines_ = 0, points_ = 0;
};

/// Exact inverse of a square rational matrix (Gauss-Jordan with the first
/// non-zero pivot; exact, so no pivoting for size is needed).
std::vector<Rational> invert(std::vector<Rational> a, std::size_t N) {
  std::vector<Rational> inv(N * N);
  for (std::size_t i = 0; i < N; ++i) inv[i * N + i] = 1;
  for (std::size_t c = 0; c < N; ++c) {
    std::size_t p = c;
    while (p < N && sgn(a[p * N + c]) == 0) ++p;
    if (p == N) throw std::logic_error("singular Bernstein collocation matrix");  // unisolvent: never
    if (p != c)
      for (std::size_t k = 0; k < N; ++k) {
        std::swap(a[p * N + k], a[c * N + k]);
        std::swap(inv[p * N + k], inv[c * N + k]);
      }
    const Rational piv = a[c * N + c];
    for (std::size_t k = 0; k < N; ++k) {
      a[c * N + k] /= piv;
      inv[c * N + k] /= piv;
    }
    for (std::size_t r = 0; r < N; ++r) {
      if (r == c || sgn(a[r * N + c]) == 0) continue;
      const Rational f = a[r * N + c];
      for (std::size_t k = 0; k < N; ++k) {
        if (sgn(a[c * N + k]) != 0) a[r * N + k] -= f * a[c * N + k];
        if (sgn(inv[c * N + k]) != 0) inv[r * N + k] -= f * inv[c * N + k];
      }
    }
  }
  return inv;
}

}  // namespace

const std::vector<Rational>& lagrange_to_bezier(int n) {
  if (n < 1 || n > kMaxGmshOrder) throw std::logic_error("lagrange_to_bezier: order out of range");
  static std::mutex mu;
  static std::map<int, std::unique_ptr<std::vector<Rational>>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[n];
  if (slot) return *slot;
  const std::vector<LatticeNode> nodes = triangle_node_layout(n);
  const std::size_t N = nodes.size();
  // A[k][q] = B_q(node k) with node k = (la, lb, lc) = ((n-i-j)/n, i/n, j/n):
  // n^n B_{IJK} = n!/(I! J! K!) (n-i-j)^I i^J j^K, an integer.
  std::vector<Rational> a(N * N);
  const mpz_class nn = [&] { mpz_class p; mpz_ui_pow_ui(p.get_mpz_t(), unsigned(n), unsigned(n)); return p; }();
  auto pw = [](long b, int e) { mpz_class p; mpz_ui_pow_ui(p.get_mpz_t(), (unsigned long)b, (unsigned long)e); return p; };
  for (std::size_t k = 0; k < N; ++k) {
    const long li = nodes[k].i, lj = nodes[k].j, la = n - li - lj;
    for (int I = n; I >= 0; --I)
      for (int J = n - I; J >= 0; --J) {
        const int K = n - I - J;
        const mpz_class v = mpz_class(binomial(n, I).get_num() * binomial(n - I, J).get_num()) * pw(la, I) *
                            pw(li, J) * pw(lj, K);
        a[k * N + bernstein_index(n, I, J)] = Rational(v, nn);
      }
  }
  for (auto& v : a) v.canonicalize();
  slot = std::make_unique<std::vector<Rational>>(invert(std::move(a), N));
  return *slot;
}

std::string msh_type_name(int type) {
  if (const int n = triangle_order(type)) return "order-" + std::to_string(n) + " triangle, type " + std::to_string(type);
  if (const int n = line_order(type)) return "order-" + std::to_string(n) + " line, type " + std::to_string(type);
  static const std::map<int, const char*> names = {
      {kMshPoint, "point"},
      {3, "4-node quadrangle"},
      {4, "4-node tetrahedron"},
      {5, "8-node hexahedron"},
      {6, "6-node prism"},
      {7, "5-node pyramid"},
      {10, "9-node quadrangle"},
      {11, "10-node tetrahedron"},
      {16, "8-node quadrangle"},
      {20, "9-node incomplete (serendipity) triangle"},
      {22, "12-node incomplete (serendipity) triangle"},
      {24, "15-node incomplete (serendipity) triangle"},
  };
  const auto it = names.find(type);
  return (it != names.end() ? std::string(it->second) + ", type " : std::string("type ")) + std::to_string(type);
}

MshImport parse_msh(const std::string& text, const std::string& name) { return Parser(text, name).run(); }

MshImport read_msh(const std::string& path, const MshReadOptions& opt) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > opt.max_bytes)
    throw InputError(path, -1, "", "the file has " + std::to_string(size) + " bytes, more than the limit of " +
                                       std::to_string(opt.max_bytes));
  const std::string text = read_file(path);
  return parse_msh(text, path);
}

}  // namespace bguard::io
