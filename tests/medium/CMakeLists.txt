# tests/medium
ncsmac_add_test_program(medium_tests TEST_PREFIX "medium."
  medium_test.cpp
)
