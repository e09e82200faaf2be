# verify: the exact verifier (issue 3). Independent of backends/.
# The det J certificate alone (jacobian_bound.*): shared with the mesh
# optimiser (optimize/), which certifies every state it accepts with it.
add_library(bguard_jacobian STATIC jacobian_bound.cpp)
target_link_libraries(bguard_jacobian PUBLIC bguard_core CGAL::CGAL)
add_library(bguard_verify STATIC
  conformance.cpp continuity.cpp partition.cpp quality.cpp verify_mesh.cpp)
target_link_libraries(bguard_verify PUBLIC bguard_core bguard_jacobian CGAL::CGAL)

# Benchmark (issue 3 performance targets), only when Google Benchmark is found.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_verify bench_verify.cpp)
  target_link_libraries(bench_verify PRIVATE bguard_verify benchmark::benchmark)
endif()
