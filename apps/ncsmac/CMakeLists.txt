add_executable(ncsmac main.cpp inspect_command.cpp report_command.cpp run_command.cpp)
target_link_libraries(ncsmac PRIVATE ncsmac_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
ncsmac_warnings(ncsmac)
