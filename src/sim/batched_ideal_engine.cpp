#include "ncsmac/sim/batched_ideal_engine.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>
#include <utility>

#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/loop_replay.hpp"
#include "ncsmac/sim/mac_pass_engine.hpp"

namespace ncsmac::sim {
namespace {

// Everything in a config besides its machines that a recorded schedule depends on (when
// batched_ideal_refusal accepts the config): the network's size and timing, the airtimes, the
// medium, the window the AoI/MSE means cover, and each loop's error model (A, Σ, M: MEF and
// pMEF rank by it, the MSE means read it).
struct ScheduleKey {
  std::size_t loop_count = 0;
  Step step_count = 0;
  Step window_first = 0, window_last = 0;
  DurationNs sample_period = 0, processing_delay = 0;
  std::optional<DurationNs> data_airtime, control_airtime, fixed_airtime;
  double bit_rate_bps = 0;
  DurationNs preamble_ns = 0, turnaround_ns = 0;
  bool capture_enabled = false;
  double capture_threshold_db = 0, rx_power_dbm = 0;
  std::vector<double> error_models;  // A, Σ, M per loop
  bool operator==(const ScheduleKey&) const = default;
};

ScheduleKey key_of(const SimulationConfig& config) {
  ScheduleKey key;
  key.loop_count = config.loops.size();
  key.step_count = config.step_count;
  key.window_first = config.window.first;
  key.window_last = config.window.last;
  key.sample_period = config.sample_period;
  key.processing_delay = config.processing_delay;
  key.data_airtime = config.data_airtime;
  key.control_airtime = config.control_airtime;
  key.fixed_airtime = config.medium.fixed_airtime_ns;
  key.bit_rate_bps = config.medium.bit_rate_bps;
  key.preamble_ns = config.medium.preamble_ns;
  key.turnaround_ns = config.medium.turnaround_ns;
  key.capture_enabled = config.medium.capture_enabled;
  key.capture_threshold_db = config.medium.capture_threshold_db;
  key.rx_power_dbm = config.medium.default_link.rx_power_dbm;
  for (const LoopSetup& loop : config.loops) {
    key.error_models.push_back(loop.system.A()(0, 0));
    key.error_models.push_back(loop.system.sigma()(0, 0));
    key.error_models.push_back(loop.design.control_cost_weight(0, 0));
  }
  return key;
}

}  // namespace

struct IdealScheduleCache::Entry {
  ScheduleKey key;
  bool recording = false;  // a repetition is recording it
  bool refused = false;    // its recording showed the loops not sampling at one instant
  std::shared_ptr<const IdealSchedule> schedule;
};

IdealScheduleCache::IdealScheduleCache() = default;
IdealScheduleCache::~IdealScheduleCache() = default;

std::string batched_ideal_refusal(const SimulationConfig& config) {
  // The MAC-pass engine's conditions, then the ideal preset's.
  if (std::string refusal = mac_pass_refusal(config); !refusal.empty()) return refusal;
  if (!config.make_gateway.target<ProtocolGatewayMaker>()->schedules) {
    return "the MAC machines are not one attach_protocol's";
  }
  if (config.phases != PhaseMode::aligned) return "the sampling phases are random";
  if (config.processing_jitter != 0) return "the radios have a processing jitter";
  if (config.rx_power_spread_db != 0) return "the received powers are spread";
  const medium::LinkModel& link = config.medium.default_link;
  if (link.loss_probability != 0 || link.gilbert_elliott) return "the default link loses frames";
  for (std::size_t i = 0; i < config.loops.size(); ++i) {
    if (config.loops[i].uplink) return fmt::format("loop {} has an uplink of its own", i + 1);
  }
  return {};
}

RecordedRun record_ideal_schedule(const SimulationConfig& config, std::uint64_t repetition,
                                  const std::atomic<bool>& stop) {
  const std::string refusal = batched_ideal_refusal(config);
  if (!refusal.empty()) throw std::invalid_argument("record_ideal_schedule: " + refusal);
  // A MAC pass records the schedule with the machines alone and replays this repetition's
  // loops; the event engine records it where the pass gives way or the replay refuses (a state
  // that stops being finite). Aligned phases: every loop samples at one instant.
  std::vector<ControllerDelivery> deliveries;
  if (std::optional<RunResult> passed = simulate_mac_pass(config, repetition, stop, deliveries)) {
    IdealSchedule schedule;
    schedule.history_steps = replay_history_steps(deliveries, config.loops.size());
    schedule.deliveries = std::move(deliveries);
    schedule.recorded = *passed;
    return RecordedRun{*std::move(passed), std::move(schedule), true};
  }
  DeliveryLog log;
  RecordedRun run{simulate_events(config, repetition, stop, &log), std::nullopt, false};
  run.one_sampling_instant = log.one_sampling_instant;
  if (!log.one_sampling_instant || run.result.steps_simulated != config.step_count) return run;
  IdealSchedule schedule;
  // The log is in step order (one sampling instant per period), and every update informs later
  // steps only (ν < t).
  if (!std::is_sorted(log.deliveries.begin(), log.deliveries.end(),
                      [](const ControllerDelivery& x, const ControllerDelivery& y) {
                        return x.before_step < y.before_step;
                      })) {
    return run;
  }
  schedule.history_steps = replay_history_steps(log.deliveries, config.loops.size());
  if (schedule.history_steps == 0) return run;
  schedule.deliveries = std::move(log.deliveries);
  schedule.recorded = run.result;
  run.schedule = std::move(schedule);
  return run;
}

std::optional<RunResult> run_ideal_schedule(const IdealSchedule& schedule,
                                            const SimulationConfig& config,
                                            std::uint64_t repetition,
                                            const std::atomic<bool>& stop) {
  RunResult result = schedule.recorded;
  result.repetition = repetition;
  if (!replay_loops(config, repetition, schedule.deliveries, schedule.history_steps, {}, {}, stop,
                    result)) {
    return std::nullopt;
  }
  return result;
}

std::optional<RunResult> simulate_batched_ideal(const SimulationConfig& config,
                                                std::uint64_t repetition,
                                                const std::atomic<bool>& stop) {
  if (!batched_ideal_refusal(config).empty()) return std::nullopt;
  IdealScheduleCache& cache = *config.make_gateway.target<ProtocolGatewayMaker>()->schedules;
  constexpr std::size_t kMaxSchedules = 4;  // configs copied and changed; beyond: the event engine
  ScheduleKey key = key_of(config);
  IdealScheduleCache::Entry* recording = nullptr;
  std::shared_ptr<const IdealSchedule> schedule;
  {
    const std::lock_guard lock(cache.mutex_);
    auto found = std::find_if(cache.entries_.begin(), cache.entries_.end(),
                              [&](const auto& entry) { return entry->key == key; });
    if (found != cache.entries_.end()) {
      if ((*found)->refused || (*found)->recording) return std::nullopt;
      if ((*found)->schedule) {
        schedule = (*found)->schedule;
      } else {
        recording = found->get();
      }
    } else {
      if (cache.entries_.size() >= kMaxSchedules) return std::nullopt;
      cache.entries_.push_back(std::make_unique<IdealScheduleCache::Entry>());
      cache.entries_.back()->key = std::move(key);
      recording = cache.entries_.back().get();
    }
    if (recording != nullptr) recording->recording = true;
  }
  if (recording != nullptr) {
    RecordedRun run;
    try {
      run = record_ideal_schedule(config, repetition, stop);
    } catch (...) {
      const std::lock_guard lock(cache.mutex_);
      recording->recording = false;
      throw;
    }
    const std::lock_guard lock(cache.mutex_);
    recording->recording = false;
    // A run that ended early leaves the entry empty: a later repetition records it.
    if (run.schedule) recording->schedule = std::make_shared<const IdealSchedule>(std::move(*run.schedule));
    recording->refused = !run.one_sampling_instant;
    return std::move(run.result);
  }
  std::optional<RunResult> result = run_ideal_schedule(*schedule, config, repetition, stop);
  if (!result) return simulate_events(config, repetition, stop);
  return result;
}

}  // namespace ncsmac::sim
