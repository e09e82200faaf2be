// Whole-file reading and atomic writing (no half-written outputs).
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "core/errors.hpp"

namespace bguard {

/// Writes `content` to `path` via a temporary file in the same directory and
/// an atomic rename: a failed or interrupted write leaves no partial file.
/// Throws IoError.
void write_file_atomically(const std::string& path, const std::string& content);

/// The same, for content produced piecewise: `produce` writes to the stream
/// (large outputs need not exist in memory at once). Throws IoError; an
/// exception from `produce` removes the temporary file and propagates.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& produce);

/// Reads a whole file. Throws IoError.
std::string read_file(const std::string& path);

}  // namespace bguard
