# tests/python: the Python module (python/) with pytest, from the build tree.
add_test(NAME python.module
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.module PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;NCSMAC_SOURCE_DIR=${PROJECT_SOURCE_DIR};NCSMAC_CLI=$<TARGET_FILE:ncsmac>"
  TIMEOUT 300)
