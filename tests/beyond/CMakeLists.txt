# ./run --beyond at reduced scale (scripts/reproduce --beyond --quick): every scenario of
# experiments/beyond/ into its store, the bound, the figures and the report; check_beyond.py
# says what is missing.
set(beyond_out ${CMAKE_CURRENT_BINARY_DIR}/reproduce-beyond-quick)
add_test(NAME beyond.reproduce_quick_makes_stores_figures_and_report
  COMMAND sh -c "rm -rf ${beyond_out} && NCSMAC=$<TARGET_FILE:ncsmac> MPLBACKEND=Agg ${PROJECT_SOURCE_DIR}/scripts/reproduce --beyond --quick --out ${beyond_out} && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_beyond.py ${beyond_out}")
set_tests_properties(beyond.reproduce_quick_makes_stores_figures_and_report PROPERTIES
  PASS_REGULAR_EXPRESSION "beyond: ok" TIMEOUT 600)
