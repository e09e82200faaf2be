# verify: the exact verifier (issue 3). Independent of backends/.
add_library(bguard_verify STATIC
  jacobian_bound.cpp conformance.cpp continuity.cpp partition.cpp quality.cpp verify_mesh.cpp)
target_link_libraries(bguard_verify PUBLIC bguard_core CGAL::CGAL)

# Benchmark (issue 3 performance targets), only when Google Benchmark is found.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_verify bench_verify.cpp)
  target_link_libraries(bench_verify PRIVATE bguard_verify benchmark::benchmark)
endif()
