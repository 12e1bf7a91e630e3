# tests/sim
ncsmac_add_test_program(sim_tests TEST_PREFIX "sim." LINKS ncsmac_experiment
  SOURCES
  batched_ideal_engine_test.cpp
  bound_inputs_test.cpp
  confidence_interval_test.cpp
  event_queue_test.cpp
  loop_timing_test.cpp
  presets_test.cpp
  run_kpis_test.cpp
  simulator_test.cpp
  simulator_digest_test.cpp
)
