#include "ncsmac/sim/batched_ideal_engine.hpp"

#include "ncsmac/sim/loop_timing.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>
#include <utility>

#include "ncsmac/control/plant.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/sim/attach_protocol.hpp"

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

// The loops' working set in the kernel, one array per field (loop k at index k): the state
// x[t] and the estimate x̂[t] of the coming step, the two noise-dependent KPI sums, the
// constants, the step's normal draws and the plant-noise streams.
struct KernelLoops {
  std::vector<double> x, estimate, error_sum, lqg_sum, a, b, f, minus_l, q, r, draws;
  std::vector<RandomStream> noise;
};

// Step t of every loop, ScalarLoopBatch::control's operations in its order (the MSE/nMSE and
// AoI sums left out: the schedule fixes them). Records x[t] and u[t] in the history rows,
// leaves x[t+1] and x̂[t+1] (the estimate's usual step; a delivery before t + 1 replaces it) in
// the arrays. The normal draws come first, one loop after another (each from its own stream);
// the arithmetic then runs over arrays in the same order per loop as ScalarLoopBatch's, which
// the compiler does two loops at a time (SSE2: each lane the same IEEE operation). True when
// some |x[t+1]|² is not at most `limit` (NaN included).
template <bool kInWindow>
bool step_loops(KernelLoops& loops, double* states, double* inputs, double limit) {
  const std::size_t n = loops.x.size();
  RandomStream* noise = loops.noise.data();
  double* draws = loops.draws.data();
  for (std::size_t k = 0; k < n; ++k) draws[k] = noise[k].normal_inline();
  double* __restrict xs = loops.x.data();
  double* __restrict estimates = loops.estimate.data();
  double* __restrict error_sums = loops.error_sum.data();
  double* __restrict lqg_sums = loops.lqg_sum.data();
  const double* __restrict a = loops.a.data();
  const double* __restrict b = loops.b.data();
  const double* __restrict f = loops.f.data();
  const double* __restrict minus_l = loops.minus_l.data();
  const double* __restrict q = loops.q.data();
  const double* __restrict r = loops.r.data();
  double* __restrict state_row = states;
  double* __restrict input_row = inputs;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = xs[k];
    const double estimate = estimates[k];
    const double u = 0.0 + minus_l[k] * estimate;
    if constexpr (kInWindow) {
      const double error = x - estimate;
      error_sums[k] += error * error;
      lqg_sums[k] += (0.0 + (0.0 + q[k] * x) * x) + (0.0 + (0.0 + r[k] * u) * u);
    }
    state_row[k] = x;
    input_row[k] = u;
    const double w = 0.0 + f[k] * draws[k];
    xs[k] = ((0.0 + a[k] * x) + b[k] * u) + w;
    estimates[k] = (0.0 + a[k] * estimate) + b[k] * u;
  }
  bool large = false;
  for (std::size_t k = 0; k < n; ++k) large |= !(xs[k] * xs[k] <= limit);
  return large;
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
  const auto* node = config.make_node.target<ProtocolNodeMaker>();
  const auto* gateway = config.make_gateway.target<ProtocolGatewayMaker>();
  if (node == nullptr || gateway == nullptr || !node->factory || node->factory != gateway->factory ||
      !gateway->schedules) {
    return "the MAC machines are not one attach_protocol's";
  }
  if (gateway->custom_policy) return "the scheduling policy is not a registered one";
  const mac::ProtocolFactory& factory = *gateway->factory;
  if (!mac::is_scheduled(factory.protocol().mechanism)) {
    return fmt::format("{} is random access: its nodes draw random numbers", factory.protocol().name);
  }
  if (factory.network().loop_count != config.loops.size() ||
      factory.network().sample_period != config.sample_period) {
    return "the MAC machines were made for another network";
  }
  if (!config.traced_loops.empty()) return "a trace is asked for";
  // Loops on grids of their own sample at more than one instant per network period.
  if (!loop_sample_periods(config).empty()) return "a loop samples at a period of its own";
  if (config.phases != PhaseMode::aligned) return "the sampling phases are random";
  if (config.processing_jitter != 0) return "the radios have a processing jitter";
  if (config.rx_power_spread_db != 0) return "the received powers are spread";
  const medium::LinkModel& link = config.medium.default_link;
  if (link.loss_probability != 0 || link.gilbert_elliott) return "the default link loses frames";
  for (std::size_t i = 0; i < config.loops.size(); ++i) {
    const LoopSetup& loop = config.loops[i];
    if (loop.uplink) return fmt::format("loop {} has an uplink of its own", i + 1);
    if (loop.system.state_dim() != 1 || loop.system.input_dim() != 1) {
      return fmt::format("loop {} is not scalar", i + 1);
    }
  }
  return {};
}

RecordedRun record_ideal_schedule(const SimulationConfig& config, std::uint64_t repetition,
                                  const std::atomic<bool>& stop) {
  const std::string refusal = batched_ideal_refusal(config);
  if (!refusal.empty()) throw std::invalid_argument("record_ideal_schedule: " + refusal);
  DeliveryLog log;
  RecordedRun run{simulate_events(config, repetition, stop, &log), std::nullopt, false};
  run.one_sampling_instant = log.one_sampling_instant;
  if (!log.one_sampling_instant || run.result.steps_simulated != config.step_count) return run;
  IdealSchedule schedule;
  for (std::size_t k = 0; k < log.deliveries.size(); ++k) {
    const ControllerDelivery& d = log.deliveries[k];
    // An update informs later steps only (ν < t), and the log is in step order.
    if (d.generated_step >= d.before_step || d.loop_index >= config.loops.size() ||
        (k > 0 && d.before_step < log.deliveries[k - 1].before_step)) {
      return run;
    }
    schedule.history_steps = std::max(schedule.history_steps, d.before_step - d.generated_step);
  }
  schedule.deliveries = std::move(log.deliveries);
  schedule.recorded = run.result;
  run.schedule = std::move(schedule);
  return run;
}

std::optional<RunResult> run_ideal_schedule(const IdealSchedule& schedule,
                                            const SimulationConfig& config,
                                            std::uint64_t repetition,
                                            const std::atomic<bool>& stop) {
  const std::size_t n = config.loops.size();
  KernelLoops loops;
  for (std::size_t i = 0; i < n; ++i) {
    const LoopSetup& setup = config.loops[i];
    const LtiSystem& system = setup.system;
    loops.a.push_back(system.A()(0, 0));
    loops.b.push_back(system.B()(0, 0));
    loops.f.push_back(noise_factor(system.sigma())(0, 0));
    loops.minus_l.push_back(-setup.design.L(0, 0));
    loops.q.push_back(system.Q()(0, 0));
    loops.r.push_back(system.R()(0, 0));
    loops.noise.emplace_back(config.seed, StreamPurpose::plant_noise, i + 1, repetition);
  }
  for (std::vector<double>* field : {&loops.x, &loops.estimate, &loops.error_sum, &loops.lqg_sum, &loops.draws}) {
    field->assign(n, 0.0);
  }
  // x[s] and u[s] of every loop for the last `depth` steps: row s mod depth.
  const auto depth = std::bit_ceil(static_cast<std::size_t>(schedule.history_steps) + 1);
  std::vector<double> states(depth * n), inputs(depth * n);
  std::vector<Step> freshest(n, 0);  // ν of the update each controller holds (x[0] known)
  const double limit = std::min(config.divergence_threshold, std::numeric_limits<double>::max());

  RunResult result = schedule.recorded;
  result.repetition = repetition;
  result.diverged = false;
  result.divergence.clear();
  auto delivery = schedule.deliveries.begin();
  const auto deliveries_end = schedule.deliveries.end();
  for (Step t = 0; t < config.step_count; ++t) {
    if (stop.load(std::memory_order_relaxed)) {
      throw SimulationStopped(fmt::format("repetition {} stopped at step {} of {}", repetition,
                                          t + 1, config.step_count));
    }
    // The updates delivered since step t − 1's samples: x̂[t] replayed from the fresher ones
    // (ScalarLoopBatch::offer_update, then its replay at step t).
    for (; delivery != deliveries_end && delivery->before_step == t; ++delivery) {
      const std::size_t k = delivery->loop_index;
      const Step nu = delivery->generated_step;
      if (nu <= freshest[k]) continue;
      freshest[k] = nu;
      double estimate = states[(static_cast<std::size_t>(nu) & (depth - 1)) * n + k];
      for (Step s = nu; s < t; ++s) {
        estimate = (0.0 + loops.a[k] * estimate) +
                   loops.b[k] * inputs[(static_cast<std::size_t>(s) & (depth - 1)) * n + k];
      }
      loops.estimate[k] = estimate;
    }
    const std::size_t row = (static_cast<std::size_t>(t) & (depth - 1)) * n;
    const bool large = config.window.contains(t)
                           ? step_loops<true>(loops, &states[row], &inputs[row], limit)
                           : step_loops<false>(loops, &states[row], &inputs[row], limit);
    if (!large) [[likely]] continue;
    // As the event engine's divergence check, loop by loop in index order.
    for (std::size_t k = 0; k < n; ++k) {
      const double norm_sq = loops.x[k] * loops.x[k];
      if (norm_sq <= limit) continue;
      if (!std::isfinite(norm_sq)) return std::nullopt;
      if (!result.diverged) {
        result.diverged = true;
        result.divergence = fmt::format("loop {} ({}) diverged at step {}: |x|^2 = {:g}", k + 1,
                                        config.loops[k].class_name, t + 1, norm_sq);
      }
    }
  }
  // LoopMetrics' means and network_metrics' mean over loops of the two noise-dependent KPIs.
  const Step first = std::max<Step>(config.window.first, 0);
  const Step last = std::min<Step>(config.window.last, config.step_count - 1);
  const double samples = last >= first ? static_cast<double>(last - first + 1) : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.network.mean_estimation_error_sq = 0;
  result.network.mean_lqg_cost = 0;
  for (std::size_t k = 0; k < n; ++k) {
    LoopResult& out = result.loops[k];
    out.class_name = config.loops[k].class_name;
    out.mean_estimation_error_sq = samples > 0 ? loops.error_sum[k] / samples : nan;
    out.mean_lqg_cost = samples > 0 ? loops.lqg_sum[k] / samples : nan;
    result.network.mean_estimation_error_sq += out.mean_estimation_error_sq;
    result.network.mean_lqg_cost += out.mean_lqg_cost;
  }
  result.network.mean_estimation_error_sq /= static_cast<double>(n);
  result.network.mean_lqg_cost /= static_cast<double>(n);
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
