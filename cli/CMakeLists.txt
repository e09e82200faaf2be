# cli: the single `bguard` executable, one file per subcommand (main.cpp dispatches).
add_executable(bguard main.cpp mesh_command.cpp verify_command.cpp gen_command.cpp bench_command.cpp
  report_command.cpp export_command.cpp import_command.cpp history_command.cpp dashboard_command.cpp python_tool.cpp
  verify_msh.cpp optimize_command.cpp clean_command.cpp)
target_link_libraries(bguard PRIVATE bguard_core bguard_backends bguard_verify bguard_datasets bguard_harness bguard_io
  bguard_optimize bguard_optimize_stage bguard_clean bguard_clipart)

# GMP allocates a block per rational; jemalloc serves those ~15 % faster than
# glibc malloc in the exact backend (measured on a 1,000-curve instance).
find_library(BGUARD_JEMALLOC NAMES jemalloc)
if(BGUARD_JEMALLOC)
  target_link_libraries(bguard PRIVATE ${BGUARD_JEMALLOC})
  target_sources(bguard PRIVATE allocator_config.cpp)  # jemalloc options (transparent huge pages)
endif()
