#include "ncsmac/sim/loop_timing.hpp"

namespace ncsmac::sim {
namespace {

// The first step t of a grid of period `period` with t · period >= at (at >= 0).
Step first_step_at_or_after(TimeNs at, DurationNs period) { return (at + period - 1) / period; }

}  // namespace

DurationNs loop_sample_period(const SimulationConfig& config, std::size_t index) {
  return config.loops[index].sample_period.value_or(config.sample_period);
}

std::vector<DurationNs> loop_sample_periods(const SimulationConfig& config) {
  bool own = false;
  for (const LoopSetup& loop : config.loops) {
    own = own || (loop.sample_period && *loop.sample_period != config.sample_period);
  }
  std::vector<DurationNs> periods;
  if (!own) return periods;
  for (std::size_t i = 0; i < config.loops.size(); ++i) {
    periods.push_back(loop_sample_period(config, i));
  }
  return periods;
}

Step loop_step_count(const SimulationConfig& config, std::size_t index) {
  const DurationNs period = loop_sample_period(config, index);
  if (period == config.sample_period) return config.step_count;
  return first_step_at_or_after(config.step_count * config.sample_period, period);
}

EvaluationWindow loop_window(const SimulationConfig& config, std::size_t index) {
  return window_at(config.window, config.sample_period, loop_sample_period(config, index));
}

EvaluationWindow window_at(const EvaluationWindow& network_window, DurationNs network_period,
                           DurationNs period) {
  if (period == network_period) return network_window;
  return EvaluationWindow{
      first_step_at_or_after(network_window.first * network_period, period),
      first_step_at_or_after((network_window.last + 1) * network_period, period) - 1};
}

}  // namespace ncsmac::sim
