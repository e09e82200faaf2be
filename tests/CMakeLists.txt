# Tests mirror the source tree: tests/core, tests/backends, tests/verify, ...
foreach(dir core backends verify datasets_gen harness cli reports)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
