# tests/control
ncsmac_add_test_program(control_tests TEST_PREFIX "control." LINKS ncsmac_control
  SOURCES
  control_loop_test.cpp
  error_model_test.cpp
  inverted_pendulum_test.cpp
  kpi_means_test.cpp
  loop_catalogue_test.cpp
  loop_metrics_test.cpp
  lqr_test.cpp
  lti_system_test.cpp
  model_checks_test.cpp
  ordered_schur_test.cpp
  plant_test.cpp
  remote_estimator_test.cpp
  riccati_test.cpp
  scalar_loop_batch_test.cpp
  zero_order_hold_test.cpp)
