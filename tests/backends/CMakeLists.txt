add_executable(test_backends test_exact_fast_paths.cpp test_predicates.cpp test_steps.cpp test_random_instances.cpp test_curve_axis.cpp test_guard.cpp test_envelope_intersection.cpp
  test_triangulate_domain.cpp test_elements.cpp test_fixtures.cpp test_constructions.cpp test_rbg_appendix.cpp test_float_certified.cpp
  test_step3_refinement.cpp)
target_link_libraries(test_backends PRIVATE bguard_backends bguard_verify bguard_datasets GTest::gtest_main)
target_compile_definitions(test_backends PRIVATE BGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_backends DISCOVERY_TIMEOUT 60)
