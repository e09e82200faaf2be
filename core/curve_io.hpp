// Reading domain curves from JSON (docs/formats.md, "Curve input").
//
// Two forms are accepted:
//  * the authors' / TriWild feature form: a JSON array of
//    {"type": "BezierCurve"|"RationalBezier"|"Line", "poles": [[x,y],...],
//     "weights" (or the misspelt "weigths"), "paras": [t0,t1], "curve_id"},
//    a Line given by "start"/"end";
//  * bguard's own versioned form {"format": "bguard-curves", "version": 1, ...}
//    with a domain mode and per-curve roles.
// A number is a JSON number (the exact double it denotes) or a string "p/q"/"p".
// A file named *.svg is read as SVG (core/svg_import.hpp): its filled region,
// refused when part of the drawing would be left out (`bguard import svg`
// reports such parts and leaves them out instead).
#pragma once

#include <string>

#include "core/curve_set.hpp"
#include "core/errors.hpp"

namespace bguard {

/// Admissible coordinate magnitudes: 0 or within [1e-100, 1e100]. Both backends
/// accept exactly the same inputs so that they can be compared on one instance;
/// the bound keeps the float backend's products (degree <= 3 in the inputs) away
/// from overflow and gradual underflow.
inline constexpr double kMaxCoordinate = 1e100;
inline constexpr double kMinNonzeroCoordinate = 1e-100;

/// Parses JSON text. `source` names the file in messages. Throws InputError.
CurveSet parse_curves(const std::string& text, const std::string& source);

/// Reads and parses a file (JSON, or SVG by its .svg name). Throws IoError
/// (unreadable) or InputError.
CurveSet read_curves(const std::string& path);

/// Writes `set` in bguard-curves v1 form (lossless numbers).
std::string curves_to_json(const CurveSet& set);

}  // namespace bguard
