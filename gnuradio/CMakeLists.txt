# The GNU Radio 3.10 module (docs/radios.md), by hand rather than gr_modtool's template:
#   ncsmac_radio       the MAC drivers without GNU Radio (static; gtest in tests/gnuradio)
#   gnuradio-ncsmac    the blocks (shared, for C++ flowgraphs and the Python module)
#   ncsmac_python      pybind11 bindings, in the build tree's python/gnuradio/ncsmac/ beside
#                      __init__.py, so PYTHONPATH=<build>/gnuradio/python gives
#                      `from gnuradio import ncsmac` (gnuradio's __init__ extends its path)
# The QA tests (python/ncsmac/qa_*.py) run from the build tree under CTest (ctest -R gnuradio).
if(NOT Gnuradio_FOUND)
  find_package(Gnuradio 3.10 REQUIRED COMPONENTS blocks fft filter analog digital pdu network)
endif()
if(NOT pybind11_FOUND)
  find_package(pybind11 REQUIRED)
endif()

# The layers the module links go into a shared library: they need position-independent code.
foreach(layer core control theory mac medium testbed)
  set_target_properties(ncsmac_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

add_library(ncsmac_radio STATIC
  lib/gateway_driver.cpp lib/mac_block_config.cpp lib/node_driver.cpp lib/stats_fields.cpp
  lib/wakeup_thread.cpp)
target_include_directories(ncsmac_radio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(ncsmac_radio PUBLIC ncsmac_mac ncsmac_testbed)
set_target_properties(ncsmac_radio PROPERTIES POSITION_INDEPENDENT_CODE ON)
ncsmac_warnings(ncsmac_radio)

add_library(gnuradio-ncsmac SHARED
  lib/channel_mixer_impl.cc lib/gateway_mac_impl.cc lib/node_mac_impl.cc lib/pdu_bytes.cc
  lib/pdu_counter_impl.cc)
target_include_directories(gnuradio-ncsmac PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gnuradio-ncsmac PUBLIC gnuradio::gnuradio-runtime PRIVATE ncsmac_radio)
ncsmac_warnings(gnuradio-ncsmac)

set(python_dir ${CMAKE_CURRENT_BINARY_DIR}/python)
pybind11_add_module(ncsmac_python python/ncsmac/bindings/python_bindings.cc)
target_link_libraries(ncsmac_python PRIVATE gnuradio-ncsmac)
set_target_properties(ncsmac_python PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${python_dir}/gnuradio/ncsmac)
# The Python blocks (PHY, channel mixer) beside the bindings: copied at configure time.
foreach(module __init__ air_trial channel_mixer phy_format phy_rx phy_tx)
  configure_file(python/ncsmac/${module}.py ${python_dir}/gnuradio/ncsmac/${module}.py COPYONLY)
endforeach()

if(NCSMAC_TESTS)
  # GNU Radio's Python is Debian's /usr/bin/python3 (another python3 may come first on PATH);
  # info-level logging, as Debian's default is debug.
  foreach(qa qa_node_mac qa_gateway_mac qa_mac_loop qa_grc_blocks qa_phy qa_channel_mixer qa_flowgraphs)
    add_test(NAME gnuradio.${qa}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/ncsmac/${qa}.py)
    set_tests_properties(gnuradio.${qa} PROPERTIES TIMEOUT 60
      ENVIRONMENT "PYTHONPATH=${python_dir};GR_CONF_LOG_LOG_LEVEL=info")
  endforeach()
  # The node-count benchmark's offline figure runs (one loop, 2 s of air).
  add_test(NAME gnuradio.bench_radio_nodes_offline
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/radio_nodes.py --offline --loops 1)
  set_tests_properties(gnuradio.bench_radio_nodes_offline PROPERTIES TIMEOUT 60
    ENVIRONMENT "PYTHONPATH=${python_dir};GR_CONF_LOG_LOG_LEVEL=info"
    PASS_REGULAR_EXPRESSION "\\| 1 \\| [0-9]+\\.[0-9]+ \\|")
  # `ncsmac testbed --radio gnuradio`: the flowgraph with the testbed's plants and controllers.
  add_test(NAME gnuradio.testbed_radio_agrees_with_the_simulator
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/ncsmac/qa_testbed_radio.py
            $<TARGET_FILE:ncsmac> ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml
            ${CMAKE_CURRENT_BINARY_DIR}/testbed_radio)
  set_tests_properties(gnuradio.testbed_radio_agrees_with_the_simulator PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "the testbed over GNU Radio agrees with the simulator"
    SKIP_REGULAR_EXPRESSION "SKIPPED: the flowgraph could not keep real time")
  add_test(NAME gnuradio.testbed_radio_time_scale_is_an_error
    COMMAND ncsmac testbed ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml
            --radio gnuradio --time-scale 2)
  set_tests_properties(gnuradio.testbed_radio_time_scale_is_an_error PROPERTIES
    PASS_REGULAR_EXPRESSION "--time-scale 2: --radio gnuradio runs in real time only.*allowed: 1")
  add_test(NAME gnuradio.testbed_radio_unknown_radio_is_an_error
    COMMAND ncsmac testbed ${PROJECT_SOURCE_DIR}/experiments/paper/contention_free.toml
            --radio usrp)
  set_tests_properties(gnuradio.testbed_radio_unknown_radio_is_an_error PROPERTIES
    PASS_REGULAR_EXPRESSION "--radio: usrp not in \\{virtual,gnuradio\\}")
  # Real time with a margin per assertion: alone, so that other tests do not eat its slots.
  set_tests_properties(gnuradio.qa_mac_loop gnuradio.qa_flowgraphs
    gnuradio.testbed_radio_agrees_with_the_simulator PROPERTIES RUN_SERIAL TRUE)
endif()
