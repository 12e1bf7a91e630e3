add_executable(control_bench control_bench.cpp)
target_link_libraries(control_bench PRIVATE ncsmac_lib benchmark::benchmark benchmark::benchmark_main)
ncsmac_warnings(control_bench)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE ncsmac_lib benchmark::benchmark)
ncsmac_warnings(sim_bench)

# One run of a sim_bench scenario, for bench/count_instructions (callgrind).
add_executable(sim_run sim_run.cpp)
target_link_libraries(sim_run PRIVATE ncsmac_lib)
ncsmac_warnings(sim_run)
