ncsmac_add_test_program(paper_tests TEST_PREFIX "paper." LINKS ncsmac_experiment
  SOURCES paper_orderings_test.cpp)

# The main job at reduced scale (./run --quick): every paper scenario into its store, every
# figure, the report; check_reproduction.py says what is missing.
set(quick_out ${CMAKE_CURRENT_BINARY_DIR}/reproduce-quick)
add_test(NAME paper.reproduce_quick_makes_stores_figures_and_report
  COMMAND sh -c "rm -rf ${quick_out} && NCSMAC=$<TARGET_FILE:ncsmac> MPLBACKEND=Agg ${PROJECT_SOURCE_DIR}/scripts/reproduce --quick --out ${quick_out} && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_reproduction.py ${quick_out}")
set_tests_properties(paper.reproduce_quick_makes_stores_figures_and_report PROPERTIES
  PASS_REGULAR_EXPRESSION "claims: ok" TIMEOUT 900)
