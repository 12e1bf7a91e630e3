# tests/theory
ncsmac_add_test_program(theory_tests TEST_PREFIX "theory." LINKS ncsmac_theory ncsmac_core
  SOURCES
  aoi_formulas_test.cpp
  scheduling_bound_test.cpp
)
