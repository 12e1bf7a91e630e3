ncsmac_add_test_program(scenario_tests LINKS ncsmac_scenario
  SOURCES run_limits_test.cpp run_scenario_test.cpp scenario_file_test.cpp sweep_test.cpp
                        toml_override_test.cpp toml_reader_test.cpp)
