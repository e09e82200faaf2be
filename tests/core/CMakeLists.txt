add_executable(test_core test_rational.cpp test_inline_rational.cpp test_curve_io.cpp test_mesh_io.cpp test_bezier.cpp test_input_checks.cpp test_file_io.cpp
  test_svg_import.cpp test_font_import.cpp)
target_link_libraries(test_core PRIVATE bguard_core GTest::gtest_main)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
# test_font_import reads the raw outline points through FreeType to check the importer against them.
target_link_libraries(test_core PRIVATE PkgConfig::FREETYPE)
target_compile_definitions(test_core PRIVATE BGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
