cmake_minimum_required(VERSION 3.20)
project(bguard VERSION 0.1.0 LANGUAGES CXX)
# Before any find_package: CGAL's config would otherwise switch BUILD_TESTING off.
include(CTest)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx gmp)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)

# Build metadata for results files (commit, build type, compiler).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE BGUARD_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BGUARD_GIT_COMMIT)
  set(BGUARD_GIT_COMMIT "unknown")
endif()

add_subdirectory(core)
add_subdirectory(backends)
add_subdirectory(verify)
add_subdirectory(optimize)
add_subdirectory(datasets_gen)
add_subdirectory(harness)
add_subdirectory(io)
add_subdirectory(clean)
add_subdirectory(cli)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
