# tests/core
ncsmac_add_test_program(core_tests TEST_PREFIX "core." LINKS ncsmac_core
  SOURCES
  bounded_vector_test.cpp
  config_error_test.cpp
  kpi_test.cpp
  linalg_test.cpp
  noise_stream_batch_test.cpp
  noise_stream_test.cpp
  random_stream_test.cpp)
