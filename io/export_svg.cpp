// SVG picture of a mesh: elements, optional iso-parameter lines, and the
// curves (docs/formats.md, "Export: SVG"). A polynomial edge, curve or
// iso-line whose exact degree (after exact degree reduction) is at most 3 is
// one exact SVG path segment (L, Q, C of the transformed control points);
// higher degrees and rational pieces are sampled (opt.samples segments),
// counted in the summary.
#include <cmath>
#include <cstdio>
#include <ostream>

#include "core/bezier.hpp"
#include "core/file_io.hpp"
#include "io/export.hpp"

namespace bguard::io {

namespace {

bool constant(const std::vector<Rational>& w) {
  for (const Rational& v : w)
    if (v != w.front()) return false;
  return true;
}

class Canvas {
 public:
  Canvas(const std::array<Vec2<double>, 2>& box, double width) {
    const double dx = box[1].x - box[0].x, dy = box[1].y - box[0].y;
    const double extent = std::max({dx, dy, 1e-300});
    scale_ = width / extent;
    x0_ = box[0].x;
    y1_ = box[1].y;
    pad_ = 0.02 * width;
    w_ = dx * scale_ + 2 * pad_;
    h_ = dy * scale_ + 2 * pad_;
  }
  double width() const { return w_; }
  double height() const { return h_; }
  /// Affine, so a Bezier curve maps to the Bezier curve of the mapped points.
  std::string point(const Vec2<double>& p) const {
    return coord((p.x - x0_) * scale_ + pad_) + ' ' + coord((y1_ - p.y) * scale_ + pad_);
  }

 private:
  static std::string coord(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  double scale_ = 1, x0_ = 0, y1_ = 0, pad_ = 0, w_ = 0, h_ = 0;
};

class PathBuilder {
 public:
  PathBuilder(const Canvas& c, int samples, ExportSummary& s) : canvas_(c), samples_(samples), sum_(s) {}
  /// Appends the piece to `d` (the first piece of a path starts it with M).
  void append(std::string& d, const CurvePiece& piece, bool start) {
    const bool rational = !piece.weights.empty() && !constant(piece.weights);
    if (start) d += "M " + canvas_.point(convert<double>(piece.points.front()));
    if (!rational) {
      const Poly<Rational> r = reduce_degree_exactly(piece.points);
      if (r.size() <= 4) {
        d += r.size() == 2 ? " L" : r.size() == 3 ? " Q" : " C";
        for (std::size_t k = 1; k < r.size(); ++k) d += ' ' + canvas_.point(convert<double>(r[k]));
        ++sum_.exact_segments;
        return;
      }
    }
    // Sampled: homogeneous de Casteljau in double arithmetic.
    const std::size_t m = piece.points.size();
    std::vector<std::array<double, 3>> h(m);
    for (std::size_t k = 0; k < m; ++k) {
      const double w = rational ? nearest_double(piece.weights[k]) : 1.0;
      h[k] = {w * nearest_double(piece.points[k].x), w * nearest_double(piece.points[k].y), w};
    }
    d += " L";
    for (int s = 1; s <= samples_; ++s) {
      const double t = double(s) / samples_;
      auto work = h;
      for (std::size_t r = m - 1; r > 0; --r)
        for (std::size_t i = 0; i < r; ++i)
          for (int c = 0; c < 3; ++c) work[i][c] = (1 - t) * work[i][c] + t * work[i + 1][c];
      d += ' ' + canvas_.point({work[0][0] / work[0][2], work[0][1] / work[0][2]});
    }
    ++sum_.sampled_segments;
  }

 private:
  const Canvas& canvas_;
  int samples_;
  ExportSummary& sum_;
};

CurvePiece edge_piece(const Mesh<Rational>& m, std::size_t t, int e) {
  CurvePiece p;
  const std::size_t base = t * m.points_per_triangle();
  for (std::size_t s : edge_control_slots(m.degree, e)) {
    p.points.push_back(m.control_points[base + s]);
    if (!m.weights.empty()) p.weights.push_back(m.weights[base + s]);
  }
  return p;
}

const char* role_colour(int role) {
  static const char* colours[] = {"#111111", "#1f5fbf", "#c0392b"};  // boundary, interface, feature
  return role >= 0 && role < 3 ? colours[role] : "#111111";
}

}  // namespace

ExportSummary export_svg(const std::string& path, const Mesh<Rational>& m, const ExportOptions& opt) {
  ExportSummary sum;
  sum.format = "svg";
  sum.degree = m.degree;
  sum.rational = is_rational(m);
  check_exportable(m, opt.source, opt.curves);
  const NodeNumbering nn = number_nodes(m);
  const std::vector<LineElement> lines = collect_lines(m, nn);
  sum.nodes = nn.node_count();
  sum.triangles = m.triangles.size();
  sum.lines = lines.size();
  const auto box = control_bbox(m);
  sum.size = std::hypot(box[1].x - box[0].x, box[1].y - box[0].y);
  const Canvas canvas(box, 1000);
  PathBuilder paths(canvas, std::max(1, opt.samples), sum);

  write_file_atomically(path, [&](std::ostream& os) {
    char head[256];
    std::snprintf(head, sizeof head,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.1f\" height=\"%.1f\" viewBox=\"0 0 %.17g %.17g\">\n",
                  canvas.width(), canvas.height(), canvas.width(), canvas.height());
    os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" << head;
    os << "<title>bguard mesh: " << m.triangles.size() << " triangles of degree " << m.degree << "</title>\n";
    os << "<g id=\"elements\" stroke=\"#555555\" stroke-width=\"0.6\" stroke-linejoin=\"round\">\n";
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      std::string d;
      for (int e = 0; e < 3; ++e) paths.append(d, edge_piece(m, t, e), e == 0);
      const bool curved = t < m.curved.size() && m.curved[t];
      os << "<path data-triangle=\"" << t << "\" fill=\"" << (curved ? "#cfe3f7" : "#f2f2f2") << "\" d=\"" << d
         << " Z\"/>\n";
      if (!os) throw IoError(path + ": write failed");
    }
    os << "</g>\n";
    if (opt.iso > 1) {
      os << "<g id=\"iso\" fill=\"none\" stroke=\"#8aa8c8\" stroke-width=\"0.35\">\n";
      for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        std::string d;
        for (int f = 0; f < 3; ++f)
          for (int k = 1; k < opt.iso; ++k) paths.append(d, iso_line(m, t, f, Rational(k) / opt.iso), true);
        os << "<path data-triangle=\"" << t << "\" d=\"" << d << "\"/>\n";
      }
      os << "</g>\n";
    }
    os << "<g id=\"curves\" fill=\"none\" stroke-width=\"2\" stroke-linecap=\"round\">\n";
    if (opt.curves) {
      // The input curves themselves, restricted to their parameter interval.
      for (std::size_t c = 0; c < opt.curves->curves.size(); ++c) {
        const InputCurve& in = opt.curves->curves[c];
        CurvePiece p;
        if (in.weights.empty() || in.is_polynomial()) {
          p.points = restrict_to(in.poles, in.t_start, in.t_end);
        } else {
          // Homogeneous restriction: (w x, w y, w) as three coordinates.
          Poly<Rational> hxy, hw;
          for (std::size_t k = 0; k < in.poles.size(); ++k) {
            hxy.push_back(in.weights[k] * in.poles[k]);
            hw.push_back({in.weights[k], Rational(0)});
          }
          hxy = restrict_to(hxy, in.t_start, in.t_end);
          hw = restrict_to(hw, in.t_start, in.t_end);
          for (std::size_t k = 0; k < hxy.size(); ++k) {
            p.points.push_back(hxy[k] / hw[k].x);
            p.weights.push_back(hw[k].x);
          }
        }
        std::string d;
        paths.append(d, p, true);
        os << "<path data-curve=\"" << c << "\" stroke=\"" << role_colour(int(in.role)) << "\" d=\"" << d << "\"/>\n";
      }
    } else {
      // Without the curves file: the curve edges (exactly the curve pieces).
      for (const LineElement& le : lines) {
        if (le.curve < 0) continue;
        std::string d;
        paths.append(d, edge_piece(m, std::size_t(le.triangle), le.edge), true);
        os << "<path data-curve=\"" << le.curve << "\" stroke=\"" << role_colour(0) << "\" d=\"" << d << "\"/>\n";
      }
    }
    os << "</g>\n</svg>\n";
  });
  return sum;
}

}  // namespace bguard::io
