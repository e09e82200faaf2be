# Harness tests (issue 5 acceptance): faults become failure rows, SIGKILL +
# resume, shards + merge, and the small units (shards, sizes, rows, datasets).
add_executable(test_harness test_units.cpp test_driver.cpp)
target_link_libraries(test_harness PRIVATE bguard_harness GTest::gtest_main)
target_compile_definitions(test_harness PRIVATE BGUARD_BINARY="$<TARGET_FILE:bguard>"
                                                BGUARD_FIXTURES="${CMAKE_SOURCE_DIR}/tests/fixtures")
add_dependencies(test_harness bguard)
gtest_discover_tests(test_harness DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
