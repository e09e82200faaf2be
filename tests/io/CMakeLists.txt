add_executable(test_io test_export.cpp)
target_link_libraries(test_io PRIVATE bguard_io GTest::gtest_main)
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)
