# cli: the single `bguard` executable. Each subcommand lives in <name>_command.cpp;
# a command whose file exists defines BGUARD_HAVE_<NAME>_COMMAND so that
# not_yet_built.cpp drops its placeholder.
file(GLOB BGUARD_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
if(NOT BGUARD_WITH_BACKENDS)
  list(FILTER BGUARD_COMMAND_SOURCES EXCLUDE REGEX "mesh_command.cpp$")
endif()
add_executable(bguard main.cpp not_yet_built.cpp ${BGUARD_COMMAND_SOURCES})
foreach(src ${BGUARD_COMMAND_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_command" "" name ${name})
  string(TOUPPER ${name} name)
  target_compile_definitions(bguard PRIVATE BGUARD_HAVE_${name}_COMMAND)
endforeach()
target_link_libraries(bguard PRIVATE bguard_core)
foreach(lib bguard_backends bguard_verify bguard_datasets bguard_harness)
  if(TARGET ${lib})
    target_link_libraries(bguard PRIVATE ${lib})
  endif()
endforeach()

# GMP allocates a block per rational; jemalloc serves those ~15 % faster than
# glibc malloc in the exact backend (measured on a 1,000-curve instance).
find_library(BGUARD_JEMALLOC NAMES jemalloc)
if(BGUARD_JEMALLOC)
  target_link_libraries(bguard PRIVATE ${BGUARD_JEMALLOC})
endif()
