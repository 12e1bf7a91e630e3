# tests/store
ncsmac_add_test_program(store_tests TEST_PREFIX "store." LINKS ncsmac_store
  SOURCES result_store_test.cpp)
target_include_directories(store_tests PRIVATE ${PROJECT_BINARY_DIR}/include)  # version.hpp
