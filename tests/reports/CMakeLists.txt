# The reports' unit tests (pytest on frozen results files), run by CTest so
# that scripts/run_tests.sh covers them.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME reports_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(reports_pytest PROPERTIES TIMEOUT 300 ENVIRONMENT "MPLBACKEND=Agg")
endif()
