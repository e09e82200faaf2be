// Whole-file reading and atomic writing (no half-written outputs).
#pragma once

#include <string>

#include "core/errors.hpp"

namespace bguard {

/// Writes `content` to `path` via a temporary file in the same directory and
/// an atomic rename: a failed or interrupted write leaves no partial file.
/// Throws IoError.
void write_file_atomically(const std::string& path, const std::string& content);

/// Reads a whole file. Throws IoError.
std::string read_file(const std::string& path);

}  // namespace bguard
