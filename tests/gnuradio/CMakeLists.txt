# tests/gnuradio: the GNU Radio module's C++ core (gnuradio/lib) without a flowgraph: the
# blocks' parameters, the node and gateway drivers, the timer thread and the stats fields.
# The blocks themselves are tested by the Python QA tests (gnuradio/CMakeLists.txt).
ncsmac_add_test_program(gnuradio_tests TEST_PREFIX "gnuradio." LINKS ncsmac_radio
  SOURCES
  gateway_driver_test.cpp
  mac_block_config_test.cpp
  node_driver_test.cpp
  driver_network.cpp
  stats_fields_test.cpp
  wakeup_thread_test.cpp
)

# The protocol as `ncsmac testbed --radio gnuradio` hands it to the blocks (the CLI's source).
ncsmac_add_test_program(testbed_flowgraph_tests TEST_PREFIX "gnuradio." LINKS ncsmac_radio
  SOURCES testbed_flowgraph_test.cpp ${PROJECT_SOURCE_DIR}/apps/ncsmac/testbed_flowgraph.cpp)
target_include_directories(testbed_flowgraph_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/ncsmac)
