add_executable(ncsmac main.cpp inspect_command.cpp path_checks.cpp protocols_command.cpp
               report_command.cpp run_command.cpp)
target_link_libraries(ncsmac PRIVATE ncsmac_experiment CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(ncsmac ncsmac_version_header)
target_include_directories(ncsmac PRIVATE ${PROJECT_BINARY_DIR}/include)
ncsmac_warnings(ncsmac)
