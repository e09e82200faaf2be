// bguard-mesh v1 JSON writer and (exact) reader. See docs/formats.md.
#pragma once

#include <string>

#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/mesh.hpp"

namespace bguard {

/// Serialises a mesh. Exact meshes (Rational) write "p/q" strings, double
/// meshes write round-trip doubles. `meta` is an optional JSON object text
/// (e.g. backend, mu, input file) stored under "meta".
std::string mesh_to_json(const Mesh<Rational>& m, const std::string& meta = "");
std::string mesh_to_json(const Mesh<double>& m, const std::string& meta = "");
/// The same text written to `path` atomically and streamed in 1 MiB chunks
/// (an exact mesh's text can be several times its size in memory). Throws IoError.
void write_mesh(const std::string& path, const Mesh<Rational>& m, const std::string& meta = "");
void write_mesh(const std::string& path, const Mesh<double>& m, const std::string& meta = "");

/// Parses a bguard-mesh v1 document into exact numbers (doubles are taken as
/// the exact values they denote). Throws InputError naming `source`.
Mesh<Rational> parse_mesh(const std::string& text, const std::string& source);
Mesh<Rational> read_mesh(const std::string& path);

}  // namespace bguard
