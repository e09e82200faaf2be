add_executable(test_cli test_cli_mesh.cpp test_cli_import.cpp test_cli_clean.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE BGUARD_BINARY="$<TARGET_FILE:bguard>" BGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_cli bguard)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(test_cli PRIVATE ${CMAKE_SOURCE_DIR})  # tests/run_command.hpp
