# scripts/nightly_local.sh end to end on a tiny generated dataset (issue 14):
# 3 shard processes against one unsharded run, through the real binary.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME nightly_local_chain
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_nightly_local.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(nightly_local_chain PROPERTIES TIMEOUT 300
                       ENVIRONMENT "MPLBACKEND=Agg;BGUARD_BIN=$<TARGET_FILE:bguard>")
endif()
