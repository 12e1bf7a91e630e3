# tests/theory
ncsmac_add_test_program(theory_tests TEST_PREFIX "theory."
  aoi_formulas_test.cpp
)
