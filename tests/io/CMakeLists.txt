add_executable(test_io test_export.cpp test_import_msh.cpp)
target_link_libraries(test_io PRIVATE bguard_io bguard_verify GTest::gtest_main)
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)
# Round trips through gmsh, VTK and meshio (Python; each test skips when its
# client is not installed).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME export_clients_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_export_clients.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(export_clients_pytest PROPERTIES TIMEOUT 600 ENVIRONMENT "BGUARD_BINARY=$<TARGET_FILE:bguard>")
  # bguard verify MESH.msh against gmsh's own meshes, Jacobians and folds.
  add_test(NAME msh_verify_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_msh_verify.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(msh_verify_pytest PROPERTIES TIMEOUT 600 ENVIRONMENT "BGUARD_BINARY=$<TARGET_FILE:bguard>")
endif()
