add_executable(test_core test_rational.cpp test_curve_io.cpp test_mesh_io.cpp test_bezier.cpp test_input_checks.cpp test_file_io.cpp)
target_link_libraries(test_core PRIVATE bguard_core GTest::gtest_main)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
