# tests/testbed: the testbed layer's codecs, counters and the virtual air without sockets, then
# (testbed.realtime_*) short real-time runs of the whole testbed through the CLI.
ncsmac_add_test_program(testbed_tests TEST_PREFIX "testbed." LINKS ncsmac_testbed
  SOURCES
  air_capture_test.cpp
  air_envelope_test.cpp
  app_protocol_test.cpp
  machine_time_test.cpp
  pcap_writer_test.cpp
  port_layout_test.cpp
  real_time_priority_test.cpp
  real_time_timer_test.cpp
  sequence_gaps_test.cpp
  testbed_clock_test.cpp
  timing_samples_test.cpp
  virtual_air_test.cpp
)

# RR and pMEF at N = 4 through `ncsmac testbed` (real processes over loopback UDP, 4 s in real
# time), against `ncsmac run` of the same scenario; check_realtime.py states the bands.
set(paper_cf ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml)
foreach(protocol round_robin pmef)
  add_test(NAME testbed.realtime_${protocol}_agrees_with_the_simulator
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_realtime.py $<TARGET_FILE:ncsmac> ${paper_cf}
            ${protocol} ${CMAKE_CURRENT_BINARY_DIR}/realtime_${protocol})
  # Real time: each test runs ~14 processes; two at once would compete for the 2 cores.
  set_tests_properties(testbed.realtime_${protocol}_agrees_with_the_simulator PROPERTIES
    TIMEOUT 90 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "testbed agrees with the simulator"
    SKIP_REGULAR_EXPRESSION "SKIPPED: the testbed could not keep real time")
endforeach()

# Grouped mode: N = 20 in four processes per role, time-scaled; every loop gets updates.
add_test(NAME testbed.grouped_run_delivers_to_every_loop
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_grouped.py $<TARGET_FILE:ncsmac> ${paper_cf}
          ${CMAKE_CURRENT_BINARY_DIR}/grouped)
set_tests_properties(testbed.grouped_run_delivers_to_every_loop PROPERTIES
  TIMEOUT 90 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "the grouped testbed delivered updates to every loop"
  SKIP_REGULAR_EXPRESSION "SKIPPED: the testbed could not keep real time")
add_test(NAME testbed.cli_last_loop_before_loop_is_an_error
  COMMAND ncsmac plant ${paper_cf} --base-port 30000 --loop 5 --last-loop 3)
set_tests_properties(testbed.cli_last_loop_before_loop_is_an_error PROPERTIES
  PASS_REGULAR_EXPRESSION "contention_free.toml: --last-loop: loop 3: allowed is 5..15")

# Malformed datagrams on every process's socket, and Ctrl-C during a run.
add_test(NAME testbed.processes_reject_bad_datagrams_and_stop_cleanly
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_process_faults.py $<TARGET_FILE:ncsmac> ${paper_cf}
          ${CMAKE_CURRENT_BINARY_DIR}/process_faults)
set_tests_properties(testbed.processes_reject_bad_datagrams_and_stop_cleanly PROPERTIES
  TIMEOUT 90 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "every process rejected bad datagrams and stopped cleanly")

# A radio, the gateway or the air killed (SIGKILL) during a run and restarted: the network is
# back within a beacon frame or poll timeout and the controllers run through the outage.
foreach(killed radio gateway air)
  add_test(NAME testbed.restart_${killed}_during_a_run
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_process_faults.py $<TARGET_FILE:ncsmac> ${paper_cf}
            ${CMAKE_CURRENT_BINARY_DIR}/process_faults restart_${killed})
  set_tests_properties(testbed.restart_${killed}_during_a_run PROPERTIES
    TIMEOUT 90 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "the network came back")
endforeach()

# The standard-library Python plant and controller of examples/ in place of the C++ ones.
add_test(NAME testbed.python_examples_interoperate
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_python_examples.py $<TARGET_FILE:ncsmac> ${paper_cf}
          ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/python_examples)
set_tests_properties(testbed.python_examples_interoperate PROPERTIES
  TIMEOUT 90 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "the Python examples interoperate with the C\\+\\+ processes")

# Bad options name the option and what is allowed.
add_test(NAME testbed.cli_time_scale_below_one_is_an_error
  COMMAND ncsmac testbed ${paper_cf} --time-scale 0.5)
set_tests_properties(testbed.cli_time_scale_below_one_is_an_error PROPERTIES
  PASS_REGULAR_EXPRESSION "--time-scale: Value 0.5 not in range 1")
add_test(NAME testbed.cli_unknown_loop_names_file_and_option
  COMMAND ncsmac plant ${paper_cf} --base-port 30000 --loop 99)
set_tests_properties(testbed.cli_unknown_loop_names_file_and_option PROPERTIES
  PASS_REGULAR_EXPRESSION "contention_free.toml: --loop: loop 99: allowed is 1..15")

# `ncsmac testbed --pcap` read back by tshark with tools/wireshark/ncsmac.lua: frames per type
# and outcome equal the air's counters (check_capture.py; fails when tshark is missing).
add_test(NAME testbed.capture_matches_the_air_counters_in_tshark
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_capture.py $<TARGET_FILE:ncsmac> ${paper_cf}
          ${PROJECT_SOURCE_DIR}/tools/wireshark/ncsmac.lua ${CMAKE_CURRENT_BINARY_DIR}/capture)
set_tests_properties(testbed.capture_matches_the_air_counters_in_tshark PROPERTIES
  TIMEOUT 90 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "the capture matches the air's counters")
