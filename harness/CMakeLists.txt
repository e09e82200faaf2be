# harness: the benchmark driver of issue 5 (bguard bench run|merge|worker).
# Runs every (instance, variant: construction x backend x o-point x mu) in an isolated worker process (the bguard
# binary itself, `bguard bench worker`), verifies every output with verify/,
# and appends one JSON line per run to RESULTS_DIR/runs.jsonl (harness/README.md).
add_library(bguard_harness STATIC
  instances.cpp tasks.cpp results.cpp context.cpp worker.cpp driver.cpp merge.cpp)
target_link_libraries(bguard_harness PUBLIC bguard_core bguard_backends bguard_verify bguard_optimize_stage)
string(TOLOWER "${CMAKE_BUILD_TYPE}" BGUARD_BUILD_TYPE_LOWER)
target_compile_definitions(bguard_harness PRIVATE
  BGUARD_GIT_COMMIT="${BGUARD_GIT_COMMIT}"
  BGUARD_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  BGUARD_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  BGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Micro-benchmarks of the per-step kernels on both backends (issue 5, item 2),
# only when Google Benchmark is found. Their JSON (--benchmark_out=F
# --benchmark_out_format=json) is read by reports/bguard_report.py --kernels.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_kernels bench_kernels.cpp)
  target_link_libraries(bench_kernels PRIVATE bguard_backends bguard_verify benchmark::benchmark)
endif()
