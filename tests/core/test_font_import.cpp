// Font glyph import (core/font_import) against the font's raw outline, read
// here through FreeType independently: every written control point is a raw
// point (font units, integers) or the exact midpoint of two consecutive raw
// off-curve points (a half-integer where FreeType's decomposition would round),
// composite glyphs are decomposed, holes come out as holes (nonzero rule).
// Fonts: fonts-dejavu-core (TrueType) and fonts-urw-base35 (CFF), installed by
// scripts/setup.sh; a missing font skips with a message.
#include <gtest/gtest.h>

#include <ft2build.h>
#include FT_FREETYPE_H

#include <filesystem>
#include <set>

#include "core/errors.hpp"
#include "core/font_import.hpp"

namespace bguard {
namespace {

const char* kTrueType = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
const char* kCff = "/usr/share/fonts/opentype/urw-base35/NimbusSans-Regular.otf";

using Pt = std::pair<Rational, Rational>;

/// The glyph's raw points, unscaled: on-curve points, off-curve points and
/// the midpoints of consecutive (cyclically) conic off-curve points.
struct Raw {
  std::set<Pt> on, off, implied;
  std::size_t contours = 0;
};

Raw raw_outline(const char* path, const std::string& glyph_name) {
  Raw r;
  FT_Library lib;
  FT_Face face;
  EXPECT_EQ(FT_Init_FreeType(&lib), 0);
  EXPECT_EQ(FT_New_Face(lib, path, 0, &face), 0);
  const FT_UInt idx = FT_Get_Name_Index(face, glyph_name.c_str());
  EXPECT_EQ(FT_Load_Glyph(face, idx, FT_LOAD_NO_SCALE | FT_LOAD_NO_HINTING), 0);
  const FT_Outline& o = face->glyph->outline;
  r.contours = std::size_t(o.n_contours);
  int first = 0;
  for (int c = 0; c < o.n_contours; ++c) {
    const int last = o.contours[c];
    for (int i = first; i <= last; ++i) {
      const int j = i == last ? first : i + 1;
      const Pt p{Rational(o.points[i].x), Rational(o.points[i].y)};
      const int tag = FT_CURVE_TAG(o.tags[i]);
      (tag == FT_CURVE_TAG_ON ? r.on : r.off).insert(p);
      if (tag == FT_CURVE_TAG_CONIC && FT_CURVE_TAG(o.tags[j]) == FT_CURVE_TAG_CONIC)
        r.implied.insert({Rational(Rational(o.points[i].x + o.points[j].x) / 2),
                          Rational(Rational(o.points[i].y + o.points[j].y) / 2)});
    }
    first = last + 1;
  }
  FT_Done_Face(face);
  FT_Done_FreeType(lib);
  return r;
}

bool have(const char* path) {
  if (std::filesystem::exists(path)) return true;
  std::fprintf(stderr, "skipping: %s not installed (scripts/setup.sh installs it)\n", path);
  return false;
}

void expect_matches_raw(const ImportResult& r, const Raw& raw, std::size_t degree) {
  std::size_t half_integers = 0;
  for (const auto& c : r.set.curves) {
    ASSERT_TRUE(c.poles.size() == 2 || c.poles.size() == degree + 1) << c.id;
    EXPECT_TRUE(c.weights.empty()) << c.id;
    for (std::size_t i = 0; i < c.poles.size(); ++i) {
      const Pt p{c.poles[i].x, c.poles[i].y};
      const bool end = i == 0 || i + 1 == c.poles.size();
      if (end) EXPECT_TRUE(raw.on.count(p) || raw.implied.count(p)) << c.id << " pole " << i;
      else EXPECT_TRUE(raw.off.count(p)) << c.id << " pole " << i;
      if (p.first.get_den() != 1 || p.second.get_den() != 1) {
        ++half_integers;
        // half-integers, not rounded
        EXPECT_TRUE(p.first.get_den() <= 2 && p.second.get_den() <= 2) << c.id;
      }
    }
  }
  if (degree == 2) EXPECT_GT(half_integers, 0u) << "this glyph has odd sums of consecutive off-curve points";
}

TEST(FontImport, TrueTypeGlyphWithHoleIsExact) {
  if (!have(kTrueType)) GTEST_SKIP();
  GlyphInfo info;
  const ImportResult r = import_font_glyph(kTrueType, "U+0061", ImportAs::fill, true, &info);  // 'a'
  EXPECT_EQ(info.name, "a");
  EXPECT_EQ(info.format, "TrueType");
  EXPECT_EQ(info.units_per_em, 2048u);
  const Raw raw = raw_outline(kTrueType, "a");
  EXPECT_EQ(info.contours, raw.contours);
  EXPECT_EQ(raw.contours, 2u);
  expect_matches_raw(r, raw, 2);
  // The bowl of 'a' is a hole: two boundary loops of opposite orientation.
  ASSERT_EQ(r.loops.size(), 2u);
  EXPECT_EQ(r.loops[0].role, "boundary");
  EXPECT_EQ(r.loops[1].role, "boundary");
  EXPECT_EQ(r.loops[0].orientation, -r.loops[1].orientation);
  EXPECT_EQ(r.set.domain, DomainMode::closed);
}

TEST(FontImport, CffGlyphIsCubicInFontUnits) {
  if (!have(kCff)) GTEST_SKIP();
  GlyphInfo info;
  const ImportResult r = import_font_glyph(kCff, "o", ImportAs::fill, true, &info);
  EXPECT_EQ(info.format, "CFF");
  const Raw raw = raw_outline(kCff, "o");
  EXPECT_TRUE(raw.implied.empty());
  expect_matches_raw(r, raw, 3);
  std::size_t cubics = 0;
  for (const auto& c : r.set.curves) cubics += c.poles.size() == 4;
  EXPECT_GT(cubics, 0u);
  ASSERT_EQ(r.loops.size(), 2u);
  EXPECT_EQ(r.loops[1].role, "boundary");
  EXPECT_EQ(r.loops[0].orientation, -r.loops[1].orientation);
}

TEST(FontImport, CompositeGlyphIsDecomposed) {
  if (!have(kTrueType)) GTEST_SKIP();
  GlyphInfo info;
  const ImportResult r = import_font_glyph(kTrueType, "aacute", ImportAs::fill, false, &info);
  EXPECT_EQ(info.components, 2u);  // 'a' and the acute accent
  const Raw a = raw_outline(kTrueType, "a");
  EXPECT_EQ(info.contours, a.contours + 1);
  ASSERT_EQ(r.loops.size(), 3u);
  // The base glyph 'a' sits unmoved: its loops are the same curves as 'a's.
  const ImportResult plain = import_font_glyph(kTrueType, "a", ImportAs::fill, false);
  std::set<std::vector<Vec2<Rational>>> base;
  for (const auto& c : plain.set.curves) base.insert(c.poles);
  std::size_t shared = 0;
  for (const auto& c : r.set.curves) shared += base.count(c.poles);
  EXPECT_EQ(shared, plain.set.curves.size());
}

TEST(FontImport, BadGlyphsAndFilesAreRefused) {
  if (!have(kTrueType)) GTEST_SKIP();
  EXPECT_THROW(import_font_glyph(kTrueType, "no-such-glyph"), InputError);
  EXPECT_THROW(import_font_glyph(kTrueType, "U+ZZ"), InputError);
  EXPECT_THROW(import_font_glyph(kTrueType, "U+0020"), InputError);  // space: no outline
  EXPECT_THROW(import_font_glyph(std::string(BGUARD_SOURCE_DIR) + "/README.md", "A"), InputError);
  EXPECT_THROW(import_font_glyph("/nonexistent/font.ttf", "A"), IoError);
}

}  // namespace
}  // namespace bguard
