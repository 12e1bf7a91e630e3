# tools/paper (figures and report from result stores) tested on synthetic stores with
# Debian's python3 (numpy, matplotlib; scipy if installed). Plain script, exit status 0/1.
add_test(NAME tools.paper_plots
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_tools.py)
set_tests_properties(tools.paper_plots PROPERTIES TIMEOUT 600 ENVIRONMENT "MPLBACKEND=Agg")

# Every claim rule of tools/paper/claims.py against stores built to a known verdict.
add_test(NAME tools.paper_claims
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_claims.py)
set_tests_properties(tools.paper_claims PROPERTIES TIMEOUT 300 ENVIRONMENT "MPLBACKEND=Agg")

# The schema ncsmac writes (its KPI columns and kpis table from the C++ definition of the
# KPIs) is the committed result_store_schema.sql the synthetic stores are built from, and
# docs/results-store.md lists the same KPIs.
set(schema_store ${CMAKE_CURRENT_BINARY_DIR}/schema_check.sqlite)
add_test(NAME tools.synthetic_store_schema_is_ncsmacs
  COMMAND sh -c "rm -f ${schema_store} && $<TARGET_FILE:ncsmac> run ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml --set network.loops=2 --set protocol.name=round_robin --set run.repetitions=1 --set run.duration_s=1 --set run.evaluation_first_step=11 --set run.evaluation_last_step=90 --db ${schema_store} --quiet >/dev/null && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/store_schema.py check ${schema_store}")
set_tests_properties(tools.synthetic_store_schema_is_ncsmacs PROPERTIES
  PASS_REGULAR_EXPRESSION "schema and KPIs agree")

# tools/paper/store.py reads its KPI columns from the store's kpis table.
add_test(NAME tools.store_kpis COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_store.py)

# Ctrl-C and SIGTERM stop figures.py and report.py with 130 / 143, one line and no traceback,
# and leave no half-written figure.
add_test(NAME tools.paper_stopping COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_stopping.py)
set_tests_properties(tools.paper_stopping PROPERTIES TIMEOUT 300 ENVIRONMENT "MPLBACKEND=Agg")
