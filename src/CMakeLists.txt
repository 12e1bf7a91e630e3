# version.hpp: the version and the git commit, rewritten at every build when they change.
set(version_header ${PROJECT_BINARY_DIR}/include/ncsmac/version.hpp)
add_custom_target(ncsmac_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${version_header}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version_header.cmake
  BYPRODUCTS ${version_header}
  COMMENT "version.hpp: ${PROJECT_VERSION} and the git commit"
  VERBATIM)

add_library(ncsmac_lib STATIC
  control/control_loop.cpp
  control/error_model.cpp
  control/inverted_pendulum.cpp
  control/loop_catalogue.cpp
  control/loop_metrics.cpp
  control/lqr.cpp
  control/lti_system.cpp
  control/model_checks.cpp
  control/plant.cpp
  control/remote_estimator.cpp
  control/riccati.cpp
  control/zero_order_hold.cpp
  core/config_error.cpp
  core/linalg.cpp
  core/random_stream.cpp
  experiment/point_record.cpp
  experiment/progress_text.cpp
  experiment/repetitions.cpp
  experiment/task_runner.cpp
  mac/adra_node.cpp
  mac/aloha_node.cpp
  mac/beacon_schedule_gateway.cpp
  mac/beacon_schedule_node.cpp
  mac/channel_reliability.cpp
  mac/crc16.cpp
  mac/data_frame_sequencer.cpp
  mac/frame.cpp
  mac/frame_schedule.cpp
  mac/gateway_age_tracker.cpp
  mac/gateway_loop_views.cpp
  mac/polling_gateway.cpp
  mac/polling_node.cpp
  mac/random_access_gateway.cpp
  mac/ranking_policy.cpp
  mac/slot_clock.cpp
  mac/slot_start_timer.cpp
  mac/slotted_aloha_node.cpp
  mac/update_buffer.cpp
  mac/wire_format.cpp
  medium/medium.cpp
  scenario/run_scenario.cpp
  scenario/scenario_file.cpp
  scenario/sweep.cpp
  scenario/toml_override.cpp
  scenario/toml_reader.cpp
  sim/confidence_interval.cpp
  sim/event_queue.cpp
  sim/presets.cpp
  sim/protocol_factory.cpp
  sim/protocol_spec.cpp
  sim/simulator.cpp
  store/result_store.cpp
  store/sqlite_database.cpp
  theory/aoi_formulas.cpp
)
set_target_properties(ncsmac_lib PROPERTIES OUTPUT_NAME ncsmac)
add_dependencies(ncsmac_lib ncsmac_version_header)
target_include_directories(ncsmac_lib PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
target_include_directories(ncsmac_lib SYSTEM PUBLIC ${PCG_INCLUDE_DIR} ${Boost_INCLUDE_DIRS})
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
target_link_libraries(ncsmac_lib PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt spdlog::spdlog
                      Threads::Threads SQLite::SQLite3 nlohmann_json::nlohmann_json)
ncsmac_warnings(ncsmac_lib)
