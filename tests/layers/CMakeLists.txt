# The build refuses an include that points up a layer (src/CMakeLists.txt). Each probe is a
# program outside the default build; its test builds it: the upward includes must fail with
# "No such file" for the header of the layer above, the control case must build.
function(ncsmac_layer_probe name link)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "MUST_FAIL_ON" "")
  add_executable(${name} EXCLUDE_FROM_ALL ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${link})
  add_test(NAME layers.${name}
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target ${name})
  if(arg_MUST_FAIL_ON)
    set_tests_properties(layers.${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${arg_MUST_FAIL_ON}: No such file or directory")
  endif()
  # One build at a time: the probes share the build tree with each other.
  set_tests_properties(layers.${name} PROPERTIES RESOURCE_LOCK build_tree)
endfunction()

ncsmac_layer_probe(mac_includes_mac ncsmac_mac)
ncsmac_layer_probe(mac_includes_sim ncsmac_mac MUST_FAIL_ON "ncsmac/sim/simulator.hpp")
ncsmac_layer_probe(control_includes_mac ncsmac_control MUST_FAIL_ON "ncsmac/mac/frame.hpp")
