add_executable(test_verify test_jacobian_bound.cpp test_cross_check.cpp test_corpus.cpp test_rational.cpp
               test_rational_filter.cpp)
target_link_libraries(test_verify PRIVATE bguard_verify GTest::gtest_main)
target_compile_definitions(test_verify PRIVATE BGUARD_BINARY="$<TARGET_FILE:bguard>"
                           BGUARD_VERIFY_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_dependencies(test_verify bguard)
gtest_discover_tests(test_verify DISCOVERY_TIMEOUT 60)
