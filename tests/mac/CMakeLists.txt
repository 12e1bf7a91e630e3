# tests/mac
ncsmac_add_test_program(mac_tests TEST_PREFIX "mac." LINKS ncsmac_mac
  SOURCES
  adra_node_test.cpp
  aloha_node_test.cpp
  bound_rate_policy_test.cpp
  beacon_schedule_gateway_test.cpp
  beacon_schedule_node_test.cpp
  channel_reliability_test.cpp
  crc16_test.cpp
  data_frame_sequencer_test.cpp
  frame_schedule_test.cpp
  grouped_ranking_index_test.cpp
  frame_test.cpp
  gateway_loop_views_test.cpp
  random_access_gateway_test.cpp
  random_access_network_test.cpp
  gateway_age_tracker_test.cpp
  max_weight_policy_test.cpp
  polling_gateway_test.cpp
  policy_registry_test.cpp
  polling_node_test.cpp
  protocol_factory_test.cpp
  protocol_registry_test.cpp
  ranked_policy_test.cpp
  ranking_policy_test.cpp
  round_robin_policy_test.cpp
  scheduling_policy_test.cpp
  scored_policy_test.cpp
  slot_clock_test.cpp
  slot_start_timer_test.cpp
  slotted_aloha_node_test.cpp
  update_buffer_test.cpp
  whittle_index_policy_test.cpp
  wire_format_test.cpp
)

# Its own program: it replaces the global operator new to count allocations.
ncsmac_add_test_program(mac_allocation_tests TEST_PREFIX "mac." LINKS ncsmac_mac
  SOURCES frame_allocation_test.cpp)
