# One test program per area; each *_test.cpp mirrors a source file. Every GoogleTest case is
# registered with CTest by gtest_discover_tests, its name optionally prefixed so that
# `ctest -R <area>` selects the area. A program links the library layers it tests (LINKS),
# and so sees no header of a layer above them (src/CMakeLists.txt):
#   ncsmac_add_test_program(NAME [TEST_PREFIX prefix] LINKS layer-target... SOURCES sources...)
function(ncsmac_add_test_program name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TEST_PREFIX" "LINKS;SOURCES")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LINKS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    NCSMAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NCSMAC_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures")
  ncsmac_warnings(${name})
  gtest_discover_tests(${name} TEST_PREFIX "${arg_TEST_PREFIX}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(core)
add_subdirectory(control)
add_subdirectory(mac)
add_subdirectory(medium)
add_subdirectory(scenario)
add_subdirectory(sim)
add_subdirectory(store)
add_subdirectory(experiment)
add_subdirectory(contract)
add_subdirectory(layers)
add_subdirectory(theory)
add_subdirectory(testbed)
if(NCSMAC_WITH_GNURADIO)
  add_subdirectory(gnuradio)
endif()
add_subdirectory(apps)
add_subdirectory(paper)
add_subdirectory(beyond)
add_subdirectory(tools)
if(NCSMAC_PYTHON)
  add_subdirectory(python)
endif()
