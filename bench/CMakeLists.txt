add_executable(control_bench control_bench.cpp)
target_link_libraries(control_bench PRIVATE ncsmac_lib benchmark::benchmark benchmark::benchmark_main)
ncsmac_warnings(control_bench)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE ncsmac_lib benchmark::benchmark)
ncsmac_warnings(sim_bench)
