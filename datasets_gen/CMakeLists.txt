# datasets_gen: the dataset generators of issue 4 (bguard gen).
add_library(bguard_datasets STATIC datasets.cpp lattice.cpp random_sets.cpp named.cpp stats.cpp)
target_include_directories(bguard_datasets PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bguard_datasets PUBLIC bguard_core)
# Determinism across machines: no fused multiply-add may change a rounded
# coordinate (detmath.hpp); -pthread for the worker threads.
target_compile_options(bguard_datasets PRIVATE -ffp-contract=off)
find_package(Threads REQUIRED)
target_link_libraries(bguard_datasets PUBLIC Threads::Threads)
# clip art (issue 13): the openclipart conversion and the clipart-like generator (datasets_gen/clipart.hpp).
add_library(bguard_clipart STATIC clipart.cpp clipart_like.cpp)
target_link_libraries(bguard_clipart PUBLIC bguard_datasets bguard_clean)
target_compile_options(bguard_clipart PRIVATE -ffp-contract=off)
