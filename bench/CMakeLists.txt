add_executable(control_bench control_bench.cpp)
target_link_libraries(control_bench PRIVATE ncsmac_control benchmark::benchmark benchmark::benchmark_main)
ncsmac_warnings(control_bench)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE ncsmac_sim benchmark::benchmark)
ncsmac_warnings(sim_bench)

# One run of a sim_bench scenario, for bench/count_instructions (callgrind).
add_executable(sim_run sim_run.cpp)
target_link_libraries(sim_run PRIVATE ncsmac_sim)
ncsmac_warnings(sim_run)

# The driver counts what sim_bench counts: 3000 steps of 15 loops, and every protocol listed.
add_test(NAME bench.sim_run_counts_the_loop_steps COMMAND sim_run round_robin 15)
set_tests_properties(bench.sim_run_counts_the_loop_steps PROPERTIES
  PASS_REGULAR_EXPRESSION "^45000 loop-steps")
add_test(NAME bench.sim_run_lists_the_protocols COMMAND sim_run --list)
set_tests_properties(bench.sim_run_lists_the_protocols PROPERTIES PASS_REGULAR_EXPRESSION
  "^aloha\nslotted_aloha\nadra\nround_robin\nmef\nwifresh\npmef\n$")

# The numpy baseline of bench/compare_numpy: under ideal round robin every loop's age runs
# 1..N, so the mean AoI is (N + 1) / 2 exactly (8 at N = 15, theory/round_robin), and a bad
# argument is refused naming it.
add_test(NAME bench.numpy_round_robin_mean_aoi
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/numpy_round_robin.py
                 --loops 15 --repetitions 20 --steps 600)
set_tests_properties(bench.numpy_round_robin_mean_aoi PROPERTIES
  PASS_REGULAR_EXPRESSION "^mean_aoi=8 mean_mse=[0-9.]+ ")
add_test(NAME bench.numpy_round_robin_refuses_zero_loops
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/numpy_round_robin.py --loops 0)
set_tests_properties(bench.numpy_round_robin_refuses_zero_loops PROPERTIES
  PASS_REGULAR_EXPRESSION "--loops must be at least 1, got 0")
