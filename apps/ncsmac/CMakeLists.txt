add_executable(ncsmac main.cpp bound_command.cpp inspect_command.cpp path_checks.cpp point_bounds.cpp protocols_command.cpp report_command.cpp
               run_command.cpp
               air_command.cpp child_processes.cpp controller_command.cpp gateway_command.cpp
               plant_command.cpp process_report_json.cpp radio_command.cpp testbed_command.cpp
               start_barrier.cpp testbed_flowgraph.cpp testbed_process.cpp testbed_run_result.cpp
               testbed_scenario.cpp
               testbed_timing_report.cpp testbed_verdict.cpp)
target_link_libraries(ncsmac PRIVATE ncsmac_experiment ncsmac_testbed CLI11::CLI11 nlohmann_json::nlohmann_json)
# Where `run` simulates (task_distribution.hpp): over MPI ranks with NCSMAC_MPI, else on this
# process's threads only.
if(NCSMAC_WITH_MPI)
  target_sources(ncsmac PRIVATE mpi_task_distribution.cpp)
  target_link_libraries(ncsmac PRIVATE MPI::MPI_CXX)
else()
  target_sources(ncsmac PRIVATE local_task_distribution.cpp)
endif()
# `testbed --radio gnuradio` (testbed_flowgraph.cpp): where the GNU Radio module's Python
# package and the virtual_air flowgraph are, when the module is built.
if(NCSMAC_WITH_GNURADIO)
  target_compile_definitions(ncsmac PRIVATE
    NCSMAC_GNURADIO_PYTHON_DIR="${PROJECT_BINARY_DIR}/gnuradio/python"
    NCSMAC_VIRTUAL_AIR_SCRIPT="${PROJECT_SOURCE_DIR}/gnuradio/flowgraphs/virtual_air.py")
endif()
add_dependencies(ncsmac ncsmac_version_header)
target_include_directories(ncsmac PRIVATE ${PROJECT_BINARY_DIR}/include)
ncsmac_warnings(ncsmac)
