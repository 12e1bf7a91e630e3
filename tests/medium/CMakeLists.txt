# tests/medium
ncsmac_add_test_program(medium_tests TEST_PREFIX "medium." LINKS ncsmac_medium
  SOURCES
  medium_test.cpp
)
