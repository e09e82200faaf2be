# core: exact numbers, the curve/mesh data model and their JSON formats.
add_library(bguard_core STATIC
  rational.cpp inline_rational.cpp rational_bezier.cpp loop_area.cpp json_number.cpp file_io.cpp curve_set.cpp curve_io.cpp mesh_io.cpp memory_budget.cpp)
target_include_directories(bguard_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bguard_core PUBLIC PkgConfig::GMPXX nlohmann_json::nlohmann_json)
target_sources(bguard_core PRIVATE input_checks.cpp)
target_link_libraries(bguard_core PRIVATE CGAL::CGAL)
# Imported curves (bguard import, SVG wherever curves are read): libxml2 for
# SVG's XML, FreeType for font outlines, MPFR for the tangents of rotations.
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET GLOBAL freetype2)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
target_sources(bguard_core PRIVATE outline.cpp svg_import.cpp font_import.cpp)
target_link_libraries(bguard_core PRIVATE PkgConfig::LIBXML2 PkgConfig::FREETYPE PkgConfig::MPFR)
