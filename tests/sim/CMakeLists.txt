# tests/sim
ncsmac_add_test_program(sim_tests TEST_PREFIX "sim." LINKS ncsmac_experiment
  SOURCES
  batched_ideal_engine_test.cpp
  bound_inputs_test.cpp
  confidence_interval_test.cpp
  event_queue_test.cpp
  loop_replay_test.cpp
  loop_timing_test.cpp
  mac_pass_engine_test.cpp
  presets_test.cpp
  run_kpis_test.cpp
  simulator_test.cpp
  simulator_digest_test.cpp
)

# Its own program: it replaces the global operator new to measure the heap per loop.
ncsmac_add_test_program(sim_memory_tests TEST_PREFIX "sim." LINKS ncsmac_experiment
  SOURCES simulator_memory_test.cpp)
