add_executable(test_clean test_clean.cpp)
target_link_libraries(test_clean PRIVATE bguard_clean bguard_core GTest::gtest_main)
gtest_discover_tests(test_clean DISCOVERY_TIMEOUT 60)
target_compile_definitions(test_clean PRIVATE BGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# clipart-like instances (datasets_gen/clipart.hpp) cleaned, checked and meshed on every construction x backend.
add_executable(test_clipart_like test_clipart_like.cpp)
target_link_libraries(test_clipart_like PRIVATE bguard_clipart bguard_clean bguard_backends bguard_verify bguard_core
  GTest::gtest_main)
gtest_discover_tests(test_clipart_like DISCOVERY_TIMEOUT 60)
# Clean-up step 0 (clean/approximate_rational.hpp): rational arcs to cubic chains, checked and meshed.
add_executable(test_approximate_rational test_approximate_rational.cpp)
target_link_libraries(test_approximate_rational PRIVATE bguard_clean bguard_backends bguard_verify bguard_core
  GTest::gtest_main)
gtest_discover_tests(test_approximate_rational DISCOVERY_TIMEOUT 60)
