# The command line, run as a user would. Each test checks the exit status or the output.
set(paper_loops ${PROJECT_SOURCE_DIR}/experiments/paper/loops.toml)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_test(NAME cli.version COMMAND ncsmac --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION
  "^${PROJECT_VERSION} \\(git (unknown|[0-9a-f]+(-dirty)?)\\)")

add_test(NAME cli.inspect_paper_text COMMAND ncsmac inspect ${paper_loops})
set_tests_properties(cli.inspect_paper_text PROPERTIES PASS_REGULAR_EXPRESSION
  "loop class pendulum \\(4x1\\).*loop class pendulum_physical \\(4x1\\)")

# The JSON output checked independently by numpy (DARE residual, gain, spectral radii, MSE).
add_test(NAME cli.inspect_paper_json_checked_by_numpy
  COMMAND sh -c "$<TARGET_FILE:ncsmac> inspect ${paper_loops} --json --max-age 30 | /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_inspect_json.py 5")

add_test(NAME cli.inspect_unknown_key_names_file_and_key COMMAND ncsmac inspect ${data}/unknown_key.toml)
set_tests_properties(cli.inspect_unknown_key_names_file_and_key PROPERTIES PASS_REGULAR_EXPRESSION
  "unknown_key.toml: loop_class.easy.sgima: unknown key; allowed here: builtin, A, B, sigma")

# The testbed runs every loop at the network's period and refuses per-loop periods by name.
add_test(NAME cli.testbed_refuses_per_loop_periods
  COMMAND ncsmac testbed ${PROJECT_SOURCE_DIR}/experiments/beyond/two_periods.toml
          --set "network.sample_periods_ms=[10, 20]" --set protocol.name=pmef)
set_tests_properties(cli.testbed_refuses_per_loop_periods PROPERTIES PASS_REGULAR_EXPRESSION
  "two_periods.toml: network.sample_periods_ms: loop 2 has a sampling period of its own; the testbed runs every loop at timing.sample_period_ms")

add_test(NAME cli.inspect_unstabilisable_is_a_clear_error COMMAND ncsmac inspect ${data}/unstabilisable.toml)
set_tests_properties(cli.inspect_unstabilisable_is_a_clear_error PROPERTIES PASS_REGULAR_EXPRESSION
  "unstabilisable.toml: loop_class.stuck: .*not stabilisable")

# An unweighted unstable mode: the Schur method's P = 1.25, L = 5/6, and the control cost
# C(1) = tr(M Sigma) = L^2 (P + R) = 25/36 * 2.25 = 1.5625.
add_test(NAME cli.inspect_unweighted_unstable_mode_uses_the_schur_method
  COMMAND ncsmac inspect ${data}/unweighted_unstable.toml)
set_tests_properties(cli.inspect_unweighted_unstable_mode_uses_the_schur_method PROPERTIES
  PASS_REGULAR_EXPRESSION "P +1\\.25\n.*Riccati: schur, 1 Newton steps after it.*tr\\(P Sigma\\) 1\\.25;.*\n +1 +1 +1 +1\\.5625\n")

add_test(NAME cli.inspect_missing_file COMMAND ncsmac inspect ${data}/does_not_exist.toml)
set_tests_properties(cli.inspect_missing_file PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.no_subcommand_is_an_error COMMAND ncsmac)
set_tests_properties(cli.no_subcommand_is_an_error PROPERTIES WILL_FAIL TRUE)

# ncsmac run on the paper's scenario, shortened: KPIs with confidence intervals, per loop.
# The contention-free sweep pinned to N = 15 (one point per protocol).
set(paper_cf ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml)
add_test(NAME cli.run_prints_kpis_with_intervals
  COMMAND ncsmac run ${paper_cf} --set network.loops=15 --set protocol.name=pmef --set run.repetitions=3 --set run.duration_s=10
          --set run.evaluation_last_step=900)
set_tests_properties(cli.run_prints_kpis_with_intervals PROPERTIES PASS_REGULAR_EXPRESSION
  "pmef with N = 15, 3 repetitions.*mean_aoi +[0-9.]+ ± .*mean_lqg_cost.*15 hard")

add_test(NAME cli.run_unknown_protocol_names_the_key
  COMMAND ncsmac run ${paper_cf} --set network.loops=15 --set protocol.name=token_ring)
set_tests_properties(cli.run_unknown_protocol_names_the_key PROPERTIES PASS_REGULAR_EXPRESSION
  "contention_free.toml: protocol.name: unknown protocol \"token_ring\"; allowed: aloha")

add_test(NAME cli.run_trace_without_loops_is_an_error
  COMMAND ncsmac run ${paper_cf} --set network.loops=15 --set protocol.name=mef --trace ${CMAKE_CURRENT_BINARY_DIR}/unused.csv)
set_tests_properties(cli.run_trace_without_loops_is_an_error PROPERTIES PASS_REGULAR_EXPRESSION
  "run.trace_loops: --trace needs loops to trace")

# The JSON result is the same at 1 and 2 threads, byte for byte.
add_test(NAME cli.run_same_result_at_any_thread_count
  COMMAND sh -c "a=$($<TARGET_FILE:ncsmac> run ${paper_cf} --set network.loops=15 --set protocol.name=wifresh --set run.repetitions=4 --set run.duration_s=6 --set run.evaluation_first_step=101 --set run.evaluation_last_step=500 --json --threads 1) && b=$($<TARGET_FILE:ncsmac> run ${paper_cf} --set network.loops=15 --set protocol.name=wifresh --set run.repetitions=4 --set run.duration_s=6 --set run.evaluation_first_step=101 --set run.evaluation_last_step=500 --json --threads 2) && [ \"$a\" = \"$b\" ] && [ -n \"$a\" ]")

# Sweeps and the result store (docs/results-store.md).
set(small_sweep ${data}/small_sweep.toml)
add_test(NAME cli.store_resumes_fails_points_and_refuses_other_scenarios
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_store.sh $<TARGET_FILE:ncsmac> ${small_sweep}
          ${CMAKE_CURRENT_BINARY_DIR}/check_store)
set_tests_properties(cli.store_resumes_fails_points_and_refuses_other_scenarios PROPERTIES
  PASS_REGULAR_EXPRESSION "all store checks passed" TIMEOUT 600)

# Sweeps over MPI ranks (docs/mpi.md): -np 2 and -np 3 give the threads' store and output bit
# for bit, a stopped MPI run resumes under MPI, a rank of another scenario is refused.
if(NCSMAC_WITH_MPI)
  add_test(NAME cli.mpi_run_equals_threads_resumes_and_refuses
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.py $<TARGET_FILE:ncsmac>
            ${MPIEXEC_EXECUTABLE} ${small_sweep} ${CMAKE_CURRENT_BINARY_DIR}/check_mpi)
  set_tests_properties(cli.mpi_run_equals_threads_resumes_and_refuses PROPERTIES
    PASS_REGULAR_EXPRESSION "all MPI checks passed" TIMEOUT 600)
endif()

add_test(NAME cli.sweep_without_db_prints_every_point
  COMMAND ncsmac run ${small_sweep} --set run.repetitions=2 --quiet)
set_tests_properties(cli.sweep_without_db_prints_every_point PROPERTIES PASS_REGULAR_EXPRESSION
  "small_sweep .*6 points, 6 done.*protocol.name=pmef network.loops=5 +done +2/2")

add_test(NAME cli.report_json_has_intervals
  COMMAND sh -c "rm -f ${CMAKE_CURRENT_BINARY_DIR}/report_json.sqlite && $<TARGET_FILE:ncsmac> run ${small_sweep} --set run.repetitions=3 --db ${CMAKE_CURRENT_BINARY_DIR}/report_json.sqlite --quiet >/dev/null; $<TARGET_FILE:ncsmac> report ${CMAKE_CURRENT_BINARY_DIR}/report_json.sqlite --json")
set_tests_properties(cli.report_json_has_intervals PROPERTIES PASS_REGULAR_EXPRESSION
  "\"label\": \"protocol.name=slotted_aloha network.loops=5\".*\"ci99_half_width\"")

# The report's ratio to the lower bound (docs/bound.md), on the network where the bound is exact.
add_test(NAME cli.report_divides_by_the_bound
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_report_bound.py $<TARGET_FILE:ncsmac>
          ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml
          ${CMAKE_CURRENT_BINARY_DIR}/report_bound.sqlite)

add_test(NAME cli.report_of_a_missing_store_is_an_error COMMAND ncsmac report ${data}/does_not_exist.sqlite)
set_tests_properties(cli.report_of_a_missing_store_is_an_error PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.sweep_bad_axis_names_the_key
  COMMAND ncsmac run ${small_sweep} --set "sweep.network.loops=3")
set_tests_properties(cli.sweep_bad_axis_names_the_key PROPERTIES PASS_REGULAR_EXPRESSION
  "small_sweep.toml: sweep.network.loops: a sweep axis is an array")

# ncsmac protocols: the registry as text and as JSON that Python reads.
add_test(NAME cli.protocols_lists_every_registered_protocol
  COMMAND sh -c "$<TARGET_FILE:ncsmac> protocols --json | /usr/bin/python3 -c 'import json, sys; print(\" \".join(p[\"name\"] + \"=\" + p[\"mechanism\"] for p in json.load(sys.stdin)[\"protocols\"]))'")
set_tests_properties(cli.protocols_lists_every_registered_protocol PROPERTIES PASS_REGULAR_EXPRESSION
  "^aloha=pure_aloha slotted_aloha=slotted_aloha adra=adra round_robin=beacon_schedule mef=beacon_schedule wifresh=polling pmef=polling\n$")
add_test(NAME cli.protocols_text_describes_each COMMAND ncsmac protocols)
set_tests_properties(cli.protocols_text_describes_each PROPERTIES PASS_REGULAR_EXPRESSION
  "pmef +pMEF +polling, policy pmef\n  polling maximum error first.*eq. polmef")

# Every KPI ncsmac defines (the store's kpis table) is in `run --json` and `report --json`,
# with its unit, and nothing else is.
set(kpi_point --set network.loops=3 --set protocol.name=pmef --set run.repetitions=2 --set run.duration_s=2
    --set run.evaluation_first_step=21 --set run.evaluation_last_step=180 --quiet)
string(REPLACE ";" " " kpi_point_text "${kpi_point}")
set(kpi_store ${CMAKE_CURRENT_BINARY_DIR}/kpi_json.sqlite)
add_test(NAME cli.run_and_report_json_have_every_kpi_with_its_unit
  COMMAND sh -c "rm -f ${kpi_store} && $<TARGET_FILE:ncsmac> run ${paper_cf} ${kpi_point_text} --db ${kpi_store} >/dev/null && $<TARGET_FILE:ncsmac> run ${paper_cf} ${kpi_point_text} --json | /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kpi_json.py ${kpi_store} && $<TARGET_FILE:ncsmac> report ${kpi_store} --json | /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kpi_json.py ${kpi_store}")
set_tests_properties(cli.run_and_report_json_have_every_kpi_with_its_unit PROPERTIES
  PASS_REGULAR_EXPRESSION "every KPI with its unit: 16 per repetition, 12 per loop.*every KPI with its unit")

# protocol.policy: any registered scheduling policy on a scheduled protocol, checked with the
# file and key.
add_test(NAME cli.run_with_another_policy
  COMMAND ncsmac run ${paper_cf} --set network.loops=4 --set protocol.name=wifresh --set protocol.policy=max_age
          --set run.repetitions=2 --set run.duration_s=2 --set run.evaluation_first_step=21 --set run.evaluation_last_step=180)
set_tests_properties(cli.run_with_another_policy PROPERTIES PASS_REGULAR_EXPRESSION
  "wifresh with N = 4, 2 repetitions.*mean_aoi +[0-9.]+ ± ")
# protocol.metric = "control_cost" end to end on both scheduled mechanisms (beacon schedule:
# MEF; polling: pMEF), shortened.
foreach(protocol mef pmef)
  add_test(NAME cli.run_${protocol}_ranks_by_control_cost
    COMMAND ncsmac run ${paper_cf} --set network.loops=6 --set protocol.name=${protocol}
            --set protocol.metric=control_cost --set run.repetitions=2 --set run.duration_s=6
            --set run.evaluation_last_step=550)
  set_tests_properties(cli.run_${protocol}_ranks_by_control_cost PROPERTIES PASS_REGULAR_EXPRESSION
    "${protocol} with N = 6, 2 repetitions.*mean_lqg_cost +[0-9.]+ ± ")
endforeach()

add_test(NAME cli.run_unknown_metric_names_the_allowed_ones
  COMMAND ncsmac run ${paper_cf} --set network.loops=4 --set protocol.name=pmef --set protocol.metric=cost)
set_tests_properties(cli.run_unknown_metric_names_the_allowed_ones PROPERTIES PASS_REGULAR_EXPRESSION
  "contention_free.toml: protocol.metric: unknown metric \"cost\"; allowed: \"nmse\", \"mse\", \"age\", \"control_cost\"")

add_test(NAME cli.run_unknown_policy_names_file_and_key
  COMMAND ncsmac run ${paper_cf} --set network.loops=4 --set protocol.name=wifresh --set protocol.policy=lottery)
set_tests_properties(cli.run_unknown_policy_names_file_and_key PROPERTIES PASS_REGULAR_EXPRESSION
  "contention_free.toml: protocol.policy: unknown scheduling policy \"lottery\"; allowed: round_robin, max_age")

# One SIGINT or SIGTERM stops a long run within a second (issue 18): exit 130 / 143, the
# finished repetitions kept and nothing of the running one, and a resume completes the sweep
# to the uninterrupted run's store.
add_test(NAME cli.run_stops_promptly_on_a_signal_and_resumes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_signal_stop.py $<TARGET_FILE:ncsmac>
          ${data}/stop_sweep.toml ${CMAKE_CURRENT_BINARY_DIR}/signal_stop)
set_tests_properties(cli.run_stops_promptly_on_a_signal_and_resumes PROPERTIES
  PASS_REGULAR_EXPRESSION "all signal checks passed" SKIP_RETURN_CODE 77 TIMEOUT 300)

# Every path argument: missing, a directory, not a regular file, unreadable (unless root),
# the wrong kind; each its own message and exit status 2.
add_test(NAME cli.paths_are_checked_each_fault_with_its_message
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_paths.sh $<TARGET_FILE:ncsmac> ${paper_cf}
          ${CMAKE_CURRENT_BINARY_DIR}/check_paths)
set_tests_properties(cli.paths_are_checked_each_fault_with_its_message PROPERTIES
  PASS_REGULAR_EXPRESSION "all path checks passed")

# What cannot finish or fit is refused on its key with the limit (scenario/run_limits.hpp):
# 1e14 steps, and a store of some 8 TB (more than any disk the tests run on has free) before
# the store file is made; a large run's work is printed before it starts.
add_test(NAME cli.run_that_cannot_finish_is_refused_with_the_limit
  COMMAND ncsmac run ${paper_cf} --set network.loops=5 --set protocol.name=pmef --set run.duration_s=1e12)
set_tests_properties(cli.run_that_cannot_finish_is_refused_with_the_limit PROPERTIES PASS_REGULAR_EXPRESSION
  "contention_free.toml: run.duration_s: 1e\\+12 s is 1e\\+14 steps of 10 ms for 5 loops, 5e\\+14 loop-steps per repetition; at most 1e\\+11")
set(too_big_store ${CMAKE_CURRENT_BINARY_DIR}/too_big.sqlite)
add_test(NAME cli.store_that_cannot_fit_is_refused_before_it_is_made
  COMMAND sh -c "rm -f ${too_big_store}; $<TARGET_FILE:ncsmac> run ${paper_cf} --set network.loops=2 --set protocol.name=pmef --set run.repetitions=100000 --set run.duration_s=20000 --set run.trace_loops=[1] --db ${too_big_store} 2>&1; status=$?; [ ! -e ${too_big_store} ] && echo \"status $status, no store made\"")
set_tests_properties(cli.store_that_cannot_fit_is_refused_before_it_is_made PROPERTIES PASS_REGULAR_EXPRESSION
  "too_big.sqlite: --db: the results would need about 8320.0 GB and the disk has .* free.*status 2, no store made")
add_test(NAME cli.large_run_prints_its_work_first
  COMMAND sh -c "timeout --preserve-status -s INT 1 $<TARGET_FILE:ncsmac> run ${paper_cf} --set network.loops=100 --set protocol.name=pmef --set run.repetitions=4 --set run.duration_s=30000 --threads 2 2>&1; echo \"status $?\"")
set_tests_properties(cli.large_run_prints_its_work_first PROPERTIES PASS_REGULAR_EXPRESSION
  "contention_free.toml: 4 repetitions to run, 1.2e\\+09 loop-steps\nstopped by SIGINT: 0 of 4 repetitions had finished; 2 running repetitions were abandoned.*status 130")

# One definition of divergence: the threshold the run used is printed and stored, and a run
# the default flags (a hard loop under pure ALOHA with N = 5 passes |x|^2 = 1e10) counts as
# diverged in run's text, JSON and the store's report.
set(diverging --set network.loops=5 --set protocol.name=aloha --set run.repetitions=2 --set run.duration_s=3
    --set run.evaluation_first_step=11 --set run.evaluation_last_step=250 --quiet)
string(REPLACE ";" " " diverging_text "${diverging}")
add_test(NAME cli.run_reports_divergence_at_the_threshold
  COMMAND ncsmac run ${PROJECT_SOURCE_DIR}/experiments/paper/random_access.toml ${diverging})
set_tests_properties(cli.run_reports_divergence_at_the_threshold PROPERTIES PASS_REGULAR_EXPRESSION
  "2 of 2 repetitions diverged \\(a state's \\|x\\|\\^2 passed run.divergence_threshold = 1e\\+10\\), e.g. loop [0-9]+ \\((easy|mid|hard)\\) diverged at step")
set(diverging_store ${CMAKE_CURRENT_BINARY_DIR}/diverging.sqlite)
add_test(NAME cli.report_counts_divergence_at_the_stored_threshold
  COMMAND sh -c "rm -f ${diverging_store} && $<TARGET_FILE:ncsmac> run ${PROJECT_SOURCE_DIR}/experiments/paper/random_access.toml ${diverging_text} --set run.divergence_threshold=1e300 --db ${diverging_store} >/dev/null && $<TARGET_FILE:ncsmac> report ${diverging_store}")
set_tests_properties(cli.report_counts_divergence_at_the_stored_threshold PROPERTIES PASS_REGULAR_EXPRESSION
  "done +2/2 .* 0\ndiverged: repetitions in which a state's \\|x\\|\\^2 passed run.divergence_threshold = 1e\\+300")

# The testbed orchestrator's real-time verdict, compiled from the CLI's sources.
ncsmac_add_test_program(testbed_verdict_tests TEST_PREFIX "cli." LINKS ncsmac_testbed ncsmac_sim
  SOURCES testbed_verdict_test.cpp ${PROJECT_SOURCE_DIR}/apps/ncsmac/testbed_verdict.cpp
          ${PROJECT_SOURCE_DIR}/apps/ncsmac/testbed_run_result.cpp)
target_include_directories(testbed_verdict_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/ncsmac)
