// Font glyph outlines as curves (docs/formats.md, "Fonts"), read with
// FreeType (Debian's libfreetype): TrueType quadratic and CFF cubic outlines
// in integer font units (FT_LOAD_NO_SCALE, no hinting). bguard does not use
// FT_Outline_Decompose: it computes the implied on-curve points of
// consecutive TrueType off-curve points exactly (half-integers) from the raw
// points and tags, where FreeType's decomposition rounds them to integers.
// TrueType composite glyphs are decomposed by bguard with each component's
// exact F2Dot14 matrix and offset (FT_LOAD_NO_RECURSE + FT_Get_SubGlyph_Info);
// point-matched components (rare) are left to FreeType's own decomposition
// and reported.
#pragma once

#include <string>
#include <vector>

#include "core/outline.hpp"

namespace bguard {

struct GlyphInfo {
  unsigned index = 0;          ///< glyph index in the font
  std::string name;            ///< glyph name when the font has names
  std::string format;          ///< FreeType's font format: "TrueType", "CFF", ...
  unsigned units_per_em = 0;
  std::size_t contours = 0, points = 0, components = 0;
};

/// `glyph`: "U+0041" (a code point through the font's charmap), "gid:36"
/// (a glyph index) or a glyph name ("A", "uni00C5"). The outline is one shape
/// with the font's fill rule (nonzero for TrueType and CFF). Throws IoError /
/// InputError (names the file and the glyph).
std::vector<Shape> read_glyph_shapes(const std::string& path, const std::string& glyph, ImportNotes& notes,
                                     GlyphInfo* info = nullptr);

/// read_glyph_shapes + outline_to_curves (notes merged).
ImportResult import_font_glyph(const std::string& path, const std::string& glyph, ImportAs as = ImportAs::fill,
                               bool run_input_checks = true, GlyphInfo* info = nullptr);

}  // namespace bguard
