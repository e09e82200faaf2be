// bguard verify MESH.msh: regularity of gmsh's Lagrange triangles (issue 14).
#pragma once

#include <string>

#include "verify/verify_mesh.hpp"

namespace bguard::cli {

/// Reads the MSH file (io/import_msh), runs the checks that need no input
/// curves (verify_regularity), prints one verdict line per element to stdout
/// and the summary to stderr, writes `report_path` when not empty. Returns
/// the documented exit code (0 every element certified regular and the edges
/// shared exactly, 1 otherwise, 3 invalid file, 5 I/O).
int run_verify_msh(const std::string& path, const std::string& report_path, const verify::VerifyOptions& opt);

}  // namespace bguard::cli
