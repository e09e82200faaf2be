// SVG files as curve input (docs/formats.md, "SVG"): paths (M/L/H/V/C/S/Q/T/
// A/Z, absolute and relative), rect (rounded too), circle, ellipse, line,
// polyline, polygon, <g>/<a>/<use>/<symbol>/<switch> with nested transforms,
// every number exact. Elliptic arcs become rational quadratics, each sweep
// below pi, exact whenever the arc's centre is rational (always for circle,
// ellipse and rounded rect); see arc_to() in the .cpp and docs/formats.md for
// the bound when it is not.
//
// XML is parsed by libxml2 (Debian's libxml2): well kept, with line numbers
// for messages and its own entity-amplification limits. It runs without
// XML_PARSE_NOENT (no entity substitution into the tree), without DTD
// loading and with XML_PARSE_NONET; an external entity loader that refuses
// everything is installed while parsing, a document declaring an external
// entity is refused, and the file size is checked before reading.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/outline.hpp"

namespace bguard {

struct SvgOptions {
  std::size_t max_bytes = std::size_t(64) << 20;  ///< larger files are refused before reading
  std::size_t max_elements = 250000;             ///< element instances, <use> expansion included
  std::size_t max_segments = 4000000;            ///< path segments, <use> expansion included
  std::size_t max_depth = 256;                   ///< nesting of groups and <use>
  ImportAs as = ImportAs::fill;
};

/// Reads the SVG file's shapes (local coordinates mapped by every transform,
/// exactly). Reported features go to `notes`. Throws IoError (unreadable) or
/// InputError (not SVG, malformed, hostile, a bad attribute: names the file,
/// the element and its line).
std::vector<Shape> read_svg_shapes(const std::string& path, const SvgOptions& opt, ImportNotes& notes);

/// read_svg_shapes + outline_to_curves; the notes of both are merged.
ImportResult import_svg(const std::string& path, const SvgOptions& opt = {}, bool run_input_checks = true);

/// True for a ".svg" name (any case).
bool has_svg_extension(const std::string& path);

}  // namespace bguard
