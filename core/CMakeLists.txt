# core: exact numbers, the curve/mesh data model and their JSON formats.
add_library(bguard_core STATIC
  rational.cpp rational_bezier.cpp json_number.cpp file_io.cpp curve_set.cpp curve_io.cpp mesh_io.cpp memory_budget.cpp)
target_include_directories(bguard_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bguard_core PUBLIC PkgConfig::GMPXX nlohmann_json::nlohmann_json)
target_sources(bguard_core PRIVATE input_checks.cpp)
target_link_libraries(bguard_core PRIVATE CGAL::CGAL)
