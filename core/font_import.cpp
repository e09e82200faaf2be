#include "core/font_import.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H
#include FT_FONT_FORMATS_H

#include <cctype>
#include <filesystem>
#include <functional>

#include "core/errors.hpp"

namespace bguard {

namespace {

// TrueType composite flags that FreeType passes through unchanged
// (OpenType 'glyf' spec): the component offset is transformed by the
// component's matrix (Apple) or not (Microsoft, FreeType's default).
constexpr FT_UInt kScaledComponentOffset = 0x800, kUnscaledComponentOffset = 0x1000;

/// An exact 2x2 matrix and offset: p -> M p + t.
struct Map2 {
  Rational xx = 1, xy = 0, yx = 0, yy = 1, tx = 0, ty = 0;
  Vec2<Rational> operator()(const Vec2<Rational>& p) const {
    return {Rational(xx * p.x + xy * p.y + tx), Rational(yx * p.x + yy * p.y + ty)};
  }
  Map2 then_inner(const Map2& n) const {  // this o n
    return {Rational(xx * n.xx + xy * n.yx), Rational(xx * n.xy + xy * n.yy), Rational(yx * n.xx + yy * n.yx),
            Rational(yx * n.xy + yy * n.yy), Rational(xx * n.tx + xy * n.ty + tx), Rational(yx * n.tx + yy * n.ty + ty)};
  }
};

struct FreeType {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  ~FreeType() {
    if (face) FT_Done_Face(face);
    if (lib) FT_Done_FreeType(lib);
  }
};

class GlyphReader {
 public:
  GlyphReader(const std::string& path, FT_Face face, ImportNotes& notes, const std::string& label, GlyphInfo& info)
      : path_(path), face_(face), notes_(notes), label_(label), info_(info) {}

  void load(FT_UInt index, const Map2& m, int depth, std::vector<Subpath>& out) {
    if (depth > 16) fail("composite glyph nesting deeper than 16");
    const FT_Int32 flags = FT_LOAD_NO_SCALE | FT_LOAD_NO_HINTING | FT_LOAD_NO_BITMAP | FT_LOAD_NO_RECURSE;
    if (FT_Error e = FT_Load_Glyph(face_, index, flags)) fail("FreeType cannot load glyph index " + std::to_string(index) + " (error " + std::to_string(e) + ")");
    FT_GlyphSlot slot = face_->glyph;
    if (slot->format == FT_GLYPH_FORMAT_COMPOSITE) {
      struct Component {
        FT_Int index;
        FT_UInt flags;
        FT_Int arg1, arg2;
        FT_Matrix matrix;
      };
      std::vector<Component> comps(slot->num_subglyphs);
      for (FT_UInt k = 0; k < slot->num_subglyphs; ++k) {
        Component& c = comps[k];
        if (FT_Get_SubGlyph_Info(slot, k, &c.index, &c.flags, &c.arg1, &c.arg2, &c.matrix))
          fail("FreeType cannot describe component " + std::to_string(k));
      }
      for (const Component& c : comps) {
        if (!(c.flags & FT_SUBGLYPH_FLAG_ARGS_ARE_XY_VALUES)) {
          point_matched_ = true;
          return;
        }
        ++info_.components;
        // FT_Matrix holds the F2Dot14 entries as 16.16: exact.
        Map2 local{Rational(c.matrix.xx, 65536), Rational(c.matrix.xy, 65536), Rational(c.matrix.yx, 65536),
                   Rational(c.matrix.yy, 65536), Rational(c.arg1), Rational(c.arg2)};
        for (Rational* q : {&local.xx, &local.xy, &local.yx, &local.yy}) q->canonicalize();
        if ((c.flags & kScaledComponentOffset) && !(c.flags & kUnscaledComponentOffset)) {
          const Vec2<Rational> t = Map2{local.xx, local.xy, local.yx, local.yy, 0, 0}({local.tx, local.ty});
          local.tx = t.x;
          local.ty = t.y;
        }
        load(FT_UInt(c.index), m.then_inner(local), depth + 1, out);
        if (point_matched_) return;
      }
      return;
    }
    if (slot->format != FT_GLYPH_FORMAT_OUTLINE) fail("glyph has no outline (a bitmap or SVG glyph)");
    outline(slot->outline, m, out);
  }

  bool point_matched() const { return point_matched_; }

  void outline(const FT_Outline& o, const Map2& m, std::vector<Subpath>& out) {
    int first = 0;
    for (int c = 0; c < o.n_contours; ++c) {
      const int last = o.contours[c];
      if (last < first || last >= o.n_points) fail("malformed outline (contour end " + std::to_string(last) + ")");
      contour(o, first, last, m, out);
      first = last + 1;
    }
    info_.contours += std::size_t(o.n_contours);
    info_.points += std::size_t(o.n_points);
  }

 private:
  const std::string& path_;
  FT_Face face_;
  ImportNotes& notes_;
  const std::string& label_;
  GlyphInfo& info_;
  bool point_matched_ = false;

  [[noreturn]] void fail(const std::string& why) const { throw InputError(path_, -1, "", label_ + ": " + why); }

  enum Tag { on, conic, cubic };

  /// One contour from the raw points and tags: implied on-curve points between
  /// consecutive conic off-points are the exact midpoints (rational).
  void contour(const FT_Outline& o, int first, int last, const Map2& m, std::vector<Subpath>& out) {
    std::vector<Vec2<Rational>> raw;
    std::vector<Tag> raw_tags;
    for (int i = first; i <= last; ++i) {
      raw.push_back(m({Rational(o.points[i].x), Rational(o.points[i].y)}));
      const int t = FT_CURVE_TAG(o.tags[i]);
      raw_tags.push_back(t == FT_CURVE_TAG_ON ? on : t == FT_CURVE_TAG_CONIC ? conic : cubic);
    }
    const std::size_t n = raw.size();
    std::vector<Vec2<Rational>> p;
    std::vector<Tag> tag;
    for (std::size_t i = 0; i < n; ++i) {
      p.push_back(raw[i]);
      tag.push_back(raw_tags[i]);
      const std::size_t j = (i + 1) % n;
      if (n > 1 && raw_tags[i] == conic && raw_tags[j] == conic) {
        p.push_back({Rational((raw[i].x + raw[j].x) / 2), Rational((raw[i].y + raw[j].y) / 2)});
        tag.push_back(on);
        notes_.add("implied on-curve point computed exactly (midpoint of two off-curve points)", label_, false);
      }
    }
    const std::size_t k = p.size();
    std::size_t s = 0;
    while (s < k && tag[s] != on) ++s;
    if (s == k) {
      notes_.add("contour without an on-curve point left out", label_, true);
      return;
    }
    Subpath sp;
    sp.closed = true;
    auto at = [&](std::size_t i) -> std::size_t { return (s + i) % k; };
    std::size_t i = 0;
    while (i < k) {
      const Vec2<Rational>& a = p[at(i)];
      const Tag t1 = tag[at(i + 1)];
      if (t1 == on) {
        sp.segments.push_back({{a, p[at(i + 1)]}, {}});
        i += 1;
      } else if (t1 == conic) {
        if (tag[at(i + 2)] != on) fail("malformed quadratic contour");
        sp.segments.push_back({{a, p[at(i + 1)], p[at(i + 2)]}, {}});
        i += 2;
      } else {
        if (tag[at(i + 2)] != cubic || tag[at(i + 3)] != on) fail("malformed cubic contour (expected two cubic control points)");
        sp.segments.push_back({{a, p[at(i + 1)], p[at(i + 2)], p[at(i + 3)]}, {}});
        i += 3;
      }
    }
    if (i != k) fail("malformed contour");
    out.push_back(std::move(sp));
  }
};

FT_UInt glyph_index(FT_Face face, const std::string& glyph, const std::string& path, std::string& label) {
  auto fail = [&](const std::string& why) { throw InputError(path, -1, "", "glyph \"" + glyph + "\": " + why); };
  if (glyph.size() > 2 && (glyph[0] == 'U' || glyph[0] == 'u') && glyph[1] == '+') {
    char* end = nullptr;
    const unsigned long cp = std::strtoul(glyph.c_str() + 2, &end, 16);
    if (*end || cp > 0x10FFFF) fail("not a code point U+XXXX");
    const FT_UInt idx = FT_Get_Char_Index(face, FT_ULong(cp));
    if (idx == 0) fail("the font maps no glyph to this code point");
    return idx;
  }
  if (glyph.rfind("gid:", 0) == 0) {
    char* end = nullptr;
    const unsigned long idx = std::strtoul(glyph.c_str() + 4, &end, 10);
    if (*end || glyph.size() == 4) fail("not a glyph index gid:N");
    if (idx >= FT_ULong(face->num_glyphs)) fail("index beyond the font's " + std::to_string(face->num_glyphs) + " glyphs");
    return FT_UInt(idx);
  }
  if (!FT_HAS_GLYPH_NAMES(face)) fail("the font has no glyph names: use U+XXXX or gid:N");
  const FT_UInt idx = FT_Get_Name_Index(face, glyph.c_str());
  if (idx == 0 && glyph != ".notdef") fail("no glyph of that name");
  (void)label;
  return idx;
}

}  // namespace

std::vector<Shape> read_glyph_shapes(const std::string& path, const std::string& glyph, ImportNotes& notes,
                                     GlyphInfo* info_out) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError("cannot read " + path + ": " + ec.message());
  if (size > (std::uintmax_t(256) << 20)) throw InputError(path, -1, "", "font file larger than 256 MiB: refused");
  FreeType ft;
  if (FT_Init_FreeType(&ft.lib)) throw std::runtime_error("FreeType: initialisation failed");
  if (FT_Error e = FT_New_Face(ft.lib, path.c_str(), 0, &ft.face))
    throw InputError(path, -1, "", "not a font FreeType can read (FreeType error " + std::to_string(e) + ")");
  if (!FT_IS_SCALABLE(ft.face)) throw InputError(path, -1, "", "a bitmap font has no outlines");
  std::string label;
  GlyphInfo info;
  info.index = glyph_index(ft.face, glyph, path, label);
  info.format = FT_Get_Font_Format(ft.face) ? FT_Get_Font_Format(ft.face) : "";
  info.units_per_em = ft.face->units_per_EM;
  if (FT_HAS_GLYPH_NAMES(ft.face)) {
    char buf[128] = {0};
    if (!FT_Get_Glyph_Name(ft.face, info.index, buf, sizeof buf)) info.name = buf;
  }
  label = "glyph \"" + glyph + "\" (index " + std::to_string(info.index) + (info.name.empty() ? "" : ", " + info.name) + ")";
  Shape shape;
  shape.element = "glyph " + (info.name.empty() ? "gid" + std::to_string(info.index) : info.name);
  GlyphReader reader(path, ft.face, notes, label, info);
  reader.load(info.index, Map2{}, 0, shape.subpaths);
  if (reader.point_matched()) {
    // Point-matched components: FreeType positions them (integer font units).
    notes.add("composite with point-matched components decomposed by FreeType", label, false);
    shape.subpaths.clear();
    info.contours = info.points = info.components = 0;
    if (FT_Error e = FT_Load_Glyph(ft.face, info.index, FT_LOAD_NO_SCALE | FT_LOAD_NO_HINTING | FT_LOAD_NO_BITMAP))
      throw InputError(path, -1, "", label + ": FreeType cannot load it (error " + std::to_string(e) + ")");
    reader.outline(ft.face->glyph->outline, Map2{}, shape.subpaths);
  }
  // The outline's own flag; TrueType and CFF glyphs fill by the nonzero rule.
  shape.rule = FillRule::nonzero;
  if (ft.face->glyph->format == FT_GLYPH_FORMAT_OUTLINE && (ft.face->glyph->outline.flags & FT_OUTLINE_EVEN_ODD_FILL))
    shape.rule = FillRule::evenodd;
  if (info_out) *info_out = info;
  std::vector<Shape> out;
  if (!shape.subpaths.empty()) out.push_back(std::move(shape));
  return out;
}

ImportResult import_font_glyph(const std::string& path, const std::string& glyph, ImportAs as, bool run_input_checks,
                               GlyphInfo* info) {
  ImportNotes notes;
  const std::vector<Shape> shapes = read_glyph_shapes(path, glyph, notes, info);
  if (shapes.empty()) throw InputError(path, -1, "", "glyph \"" + glyph + "\" has no outline (an empty glyph such as a space)");
  OutlineOptions oo;
  oo.as = as;
  oo.run_input_checks = run_input_checks;
  ImportResult r = outline_to_curves(shapes, path, oo);
  r.notes.merge(notes);
  return r;
}

}  // namespace bguard
