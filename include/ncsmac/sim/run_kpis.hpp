// The KPIs of a simulation run, in the order of the result store's columns: per repetition
// the network's (table `repetitions`) and per loop (table `loop_results`). Each is a
// KpiMeans KPI (control/kpi_means.hpp) or one of the run's counters below; the store, the
// CLI and the Python tools (through the store's `kpis` table) take their KPIs from here.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "ncsmac/control/kpi_means.hpp"
#include "ncsmac/core/kpi.hpp"
#include "ncsmac/sim/run_result.hpp"

namespace ncsmac::sim {

namespace run_kpis_detail {
constexpr const KpiMeans& network_means(const RunResult& run) { return run.network; }
constexpr const KpiMeans& loop_means(const LoopResult& loop) { return loop; }
constexpr std::int64_t count(std::uint64_t n) { return static_cast<std::int64_t>(n); }
// A poll round-trip time; NaN (NULL in the store) when the run had no round trips.
inline double poll_time_ms(const RunResult& run, double time_ms) {
  return run.poll_round_trips > 0 ? time_ms : std::nan("");
}
}  // namespace run_kpis_detail

// Counters are over the whole run, the means over the evaluation window.
inline constexpr auto kRepetitionKpis = joined(
    kpi_means_kpis<RunResult, &run_kpis_detail::network_means>,
    std::array<Kpi<RunResult>, 10>{{
        {"transmissions", "frames", "frames put on the air over the whole run, the GW's included",
         [](const RunResult& r) { return run_kpis_detail::count(r.transmissions); }},
        {"deliveries", "frames", "data frames the GW received over the whole run",
         [](const RunResult& r) { return run_kpis_detail::count(r.deliveries); }},
        {"collisions", "frames", "data frames lost to a collision at the GW over the whole run",
         [](const RunResult& r) { return run_kpis_detail::count(r.collisions); }},
        {"poll_round_trips", "round trips",
         "polls answered by a data frame the GW received before the poll timed out (0 without polling)",
         [](const RunResult& r) { return run_kpis_detail::count(r.poll_round_trips); }},
        {"mean_poll_round_trip_ms", "ms",
         "mean time from the GW's poll to the end of its answer at the GW, as the GW measures it (NULL without round trips)",
         [](const RunResult& r) { return run_kpis_detail::poll_time_ms(r, r.mean_poll_round_trip_ms); }},
        {"max_poll_round_trip_ms", "ms", "longest poll round trip (NULL without round trips)",
         [](const RunResult& r) { return run_kpis_detail::poll_time_ms(r, r.max_poll_round_trip_ms); }},
        {"poll_timeouts", "polls", "polls the GW gave up after the poll timeout without an answer (0 without polling)",
         [](const RunResult& r) { return run_kpis_detail::count(r.poll_timeouts); }},
        {"late_poll_answers", "frames",
         "answers the GW received after their poll had timed out: not round trips (0 without polling)",
         [](const RunResult& r) { return run_kpis_detail::count(r.late_poll_answers); }},
        {"diverged", "0/1",
         "1 when a state's squared norm passed run.divergence_threshold (points.divergence_threshold, "
         "default 1e10) or stopped being finite; the run goes on until a state is not finite",
         [](const RunResult& r) -> std::int64_t { return r.diverged ? 1 : 0; }},
        {"steps_simulated", "steps", "sampling periods simulated (fewer when a state stopped being finite)",
         [](const RunResult& r) { return r.steps_simulated; }},
    }});

inline constexpr auto kLoopKpis = joined(
    kpi_means_kpis<LoopResult, &run_kpis_detail::loop_means>,
    std::array<Kpi<LoopResult>, 6>{{
        {"transmissions", "frames", "data frames the loop's node sent over the whole run",
         [](const LoopResult& l) { return run_kpis_detail::count(l.transmissions); }},
        {"deliveries", "frames", "the node's data frames (updates) the GW received",
         [](const LoopResult& l) { return run_kpis_detail::count(l.deliveries); }},
        {"collisions", "frames", "the node's data frames lost to a collision at the GW",
         [](const LoopResult& l) { return run_kpis_detail::count(l.collisions); }},
        {"link_losses", "frames", "the node's data frames lost on the link (medium reliability)",
         [](const LoopResult& l) { return run_kpis_detail::count(l.link_losses); }},
        {"half_duplex_losses", "frames", "the node's data frames lost because the GW was sending",
         [](const LoopResult& l) { return run_kpis_detail::count(l.half_duplex_losses); }},
        {"delivery_share", "1", "this loop's share of all deliveries (they sum to 1 over loops)",
         [](const LoopResult& l) { return l.delivery_share; }},
    }});

}  // namespace ncsmac::sim
