// What one testbed process measured and counted, handed to the orchestrator when it ends:
// its timing samples by name (steady-clock ns), its counters by name and, for a controller,
// its loop's KPI means over the evaluation window.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "ncsmac/control/kpi_means.hpp"
#include "ncsmac/testbed/timing_samples.hpp"

namespace ncsmac::testbed {

// The timing quantities every report may hold (their names in `timings`).
namespace timing {
inline constexpr const char* timer_lateness = "timer_lateness";
inline constexpr const char* slot_start_error = "slot_start_error";
inline constexpr const char* start_lateness = "start_lateness";
inline constexpr const char* poll_round_trip = "poll_round_trip";
inline constexpr const char* sample_to_controller = "sample_to_controller";
inline constexpr const char* update_interval = "update_interval";
}  // namespace timing

struct ProcessReport {
  std::string role;        // "plant", "controller", "radio", "gateway", "air"
  std::uint32_t loop = 0;  // a mac::LoopId; 0 for the gateway and the air
  std::map<std::string, TimingSamples> timings;
  std::map<std::string, std::uint64_t> counters;
  std::optional<KpiMeans> kpis;
};

}  // namespace ncsmac::testbed
