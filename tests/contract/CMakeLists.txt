# tests/contract: the MAC machines' sans-I/O contract, observed inside simulator runs, and the
# time contract
ncsmac_add_test_program(contract_tests TEST_PREFIX "contract." LINKS ncsmac_sim
  SOURCES
  hostile_runtime_test.cpp
  protocol_contract_test.cpp
  time_contract_test.cpp
)
