#include "testbed_run_result.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace ncsmac::cli {
namespace {

const testbed::ProcessReport& find_report(const std::vector<testbed::ProcessReport>& reports,
                                          const std::string& role, std::uint16_t loop) {
  for (const testbed::ProcessReport& r : reports) {
    if (r.role == role && r.loop == loop) return r;
  }
  throw std::runtime_error(fmt::format("the {} {}report is missing", role,
                                       loop ? fmt::format("of loop {} ", loop) : ""));
}

std::uint64_t counter(const testbed::ProcessReport& report, const std::string& name) {
  const auto it = report.counters.find(name);
  return it == report.counters.end() ? 0 : it->second;
}

}  // namespace

sim::RunResult testbed_run_result(const testbed::TestbedSetup& setup,
                                  const std::vector<testbed::ProcessReport>& reports) {
  sim::RunResult result;
  result.repetition = setup.repetition;
  const testbed::ProcessReport& air = find_report(reports, "air", 0);
  const testbed::ProcessReport& gateway = find_report(reports, "gateway", 0);
  const auto n = static_cast<double>(setup.loop_count());
  result.steps_simulated = setup.step_count;
  for (std::size_t i = 1; i <= setup.loop_count(); ++i) {
    const testbed::ProcessReport& controller =
        find_report(reports, "controller", static_cast<std::uint16_t>(i));
    if (!controller.kpis)
      throw std::runtime_error(fmt::format("the controller of loop {} reported no KPIs", i));
    sim::LoopResult loop;
    static_cast<KpiMeans&>(loop) = *controller.kpis;
    loop.class_name = setup.loops[i - 1].class_name;
    const std::string prefix = fmt::format("loop{}.", i);
    loop.transmissions = counter(air, prefix + "transmissions");
    loop.deliveries = counter(air, prefix + "deliveries");
    loop.collisions = counter(air, prefix + "collisions");
    loop.link_losses = counter(air, prefix + "link_losses");
    loop.half_duplex_losses = counter(air, prefix + "half_duplex_losses");
    result.deliveries += loop.deliveries;
    result.collisions += loop.collisions;
    // The network's means are the loops' means averaged (control/loop_metrics.hpp).
    result.network.mean_aoi += loop.mean_aoi / n;
    result.network.mean_mse += loop.mean_mse / n;
    result.network.mean_nmse += loop.mean_nmse / n;
    result.network.mean_estimation_error_sq += loop.mean_estimation_error_sq / n;
    result.network.mean_lqg_cost += loop.mean_lqg_cost / n;
    result.network.max_aoi = std::max(result.network.max_aoi, loop.max_aoi);
    result.steps_simulated = std::min<Step>(
        result.steps_simulated, static_cast<Step>(counter(controller, "steps_controlled")));
    result.loops.push_back(std::move(loop));
  }
  for (sim::LoopResult& loop : result.loops) {
    loop.delivery_share = result.deliveries > 0 ? static_cast<double>(loop.deliveries) /
                                                      static_cast<double>(result.deliveries)
                                                : 0.0;
  }
  result.transmissions = counter(air, "transmissions");
  result.poll_round_trips = counter(gateway, "poll_round_trips");
  result.poll_timeouts = counter(gateway, "poll_timeouts");
  result.late_poll_answers = counter(gateway, "late_poll_answers");
  if (result.poll_round_trips > 0) {
    result.mean_poll_round_trip_ms =
        static_cast<double>(counter(gateway, "poll_round_trip_total_ns")) * 1e-6 /
        static_cast<double>(result.poll_round_trips);
    result.max_poll_round_trip_ms =
        static_cast<double>(counter(gateway, "poll_round_trip_max_ns")) * 1e-6;
  }
  return result;
}

void TestbedTiming::add(const testbed::ProcessReport& report, std::int64_t overload_ns) {
  for (const auto& [name, samples] : report.timings)
    timings[report.role + "." + name].merge(samples);
  std::uint64_t& overloaded = counters[report.role + ".overloaded_timers"];
  if (const auto lateness = report.timings.find(testbed::timing::timer_lateness);
      lateness != report.timings.end()) {
    for (const std::int64_t ns : lateness->second.samples()) overloaded += ns > overload_ns ? 1 : 0;
  }
  for (const auto& [name, value] : report.counters) {
    if (name.rfind("loop", 0) == 0) continue;  // per-loop frame counters: in the store
    counters[report.role + "." + name] += value;
  }
}

void TestbedTiming::merge(const TestbedTiming& other) {
  for (const auto& [name, samples] : other.timings) timings[name].merge(samples);
  for (const auto& [name, value] : other.counters) counters[name] += value;
}

}  // namespace ncsmac::cli
