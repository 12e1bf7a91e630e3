# tests/mac
ncsmac_add_test_program(mac_tests TEST_PREFIX "mac."
  crc16_test.cpp
  frame_test.cpp
  slot_clock_test.cpp
  update_buffer_test.cpp
  wire_format_test.cpp
)
