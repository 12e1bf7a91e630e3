# tools/paper (figures and report from result stores) tested on synthetic stores with
# Debian's python3 (numpy, matplotlib; scipy if installed). Plain script, exit status 0/1.
add_test(NAME tools.paper_plots
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_tools.py)
set_tests_properties(tools.paper_plots PROPERTIES TIMEOUT 600 ENVIRONMENT "MPLBACKEND=Agg")

# Every claim rule of tools/paper/claims.py against stores built to a known verdict.
add_test(NAME tools.paper_claims
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_claims.py)
set_tests_properties(tools.paper_claims PROPERTIES TIMEOUT 300 ENVIRONMENT "MPLBACKEND=Agg")
