# Tests mirror the source tree: tests/core, tests/backends, tests/verify, ...
foreach(dir core backends verify optimize datasets_gen harness cli reports io scripts clean)
  add_subdirectory(${dir})
endforeach()
