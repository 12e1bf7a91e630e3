# tests/experiment
ncsmac_add_test_program(experiment_tests TEST_PREFIX "experiment." LINKS ncsmac_experiment
  SOURCES
  point_record_test.cpp
  progress_text_test.cpp
  repetitions_test.cpp
  run_result_codec_test.cpp
  simulation_pool_test.cpp
  task_runner_test.cpp
)
