#include "ncsmac/testbed/controller_process.hpp"

#include <spdlog/spdlog.h>

namespace ncsmac::testbed {

ControllerProcess::ControllerProcess(asio::io_context& io, const TestbedSetup& setup,
                                     const TestbedClock& clock, const PortLayout& ports,
                                     const asio::ip::address& address, mac::LoopId loop,
                                     std::function<void()> done)
    : setup_(setup),
      clock_(clock),
      ports_(ports),
      loop_(loop),
      done_(std::move(done)),
      model_(setup.loop(loop)),
      error_model_(model_.system.A(), model_.system.sigma()),
      // The controller knows x[0] = 0, as the simulator's (ν(1) = 0).
      estimator_(model_.system.A(), model_.system.B(), 0, Vector::Zero(model_.system.state_dim())),
      metrics_(setup.window),
      socket_(io, address, ports.controller(loop),
              [this](std::span<const std::uint8_t> d) { on_datagram(d); }),
      timer_(io, clock, report_.timings[timing::timer_lateness],
             [this](TimeNs now) { on_instant(now); }),
      give_up_(io, clock, report_.timings[timing::timer_lateness], [this](TimeNs) { finish(); }) {
  report_.role = "controller";
  report_.loop = loop;
  report_.timings[timing::sample_to_controller];
  report_.timings[timing::update_interval];
  for (const char* counter :
       {"updates", "updates_used", "steps_controlled", "steps_recorded", "truths_missing",
        "datagrams_rejected"}) {
    report_.counters[counter] = 0;
  }
  gaps_.count_into(report_.counters);
}

void ControllerProcess::start() {
  timer_.arm(sampling_instant(setup_, loop_, 0));
}

void ControllerProcess::on_instant(TimeNs) {
  const Step t = next_step_;
  Pending pending;
  pending.estimate = estimator_.estimate(t);
  pending.input = -model_.design.L * pending.estimate;
  estimator_.apply_input(t, pending.input);
  pending.age = estimator_.age();
  AppMessage input;
  input.type = AppMessageType::input;
  input.loop_id = loop_;
  input.sequence = input_sequence_++;
  input.step = t;
  input.sent_ns = clock_.now();
  input.values.assign(pending.input.data(), pending.input.data() + pending.input.size());
  socket_.send(ports_.plant(loop_), encode(input));
  ++report_.counters["steps_controlled"];
  pending_.emplace(t, std::move(pending));
  next_step_ = t + 1;
  // Updates held for this step's successor may now be offered.
  for (auto held = held_.begin(); held != held_.end();) {
    if (held->step >= next_step_) {
      ++held;
      continue;
    }
    Vector state(static_cast<Eigen::Index>(held->values.size()));
    for (Eigen::Index k = 0; k < state.size(); ++k)
      state(k) = held->values[static_cast<std::size_t>(k)];
    if (estimator_.offer(held->step, state)) ++report_.counters["updates_used"];
    held = held_.erase(held);
  }
  record_ready();
  if (next_step_ >= setup_.step_count) {
    // The last truth follows its sample at once; one sampling period is ample.
    give_up_.arm(sampling_instant(setup_, loop_, next_step_));
    return;
  }
  timer_.arm(sampling_instant(setup_, loop_, next_step_));
}

void ControllerProcess::on_datagram(std::span<const std::uint8_t> datagram) {
  const AppDecodeResult decoded = decode_app_message(datagram);
  const auto* message = std::get_if<AppMessage>(&decoded);
  const auto n = static_cast<std::size_t>(model_.system.state_dim());
  if (message == nullptr || message->loop_id != loop_ || message->values.size() != n ||
      (message->type != AppMessageType::update && message->type != AppMessageType::truth)) {
    ++report_.counters["datagrams_rejected"];
    return;
  }
  const SequenceVerdict verdict =
      gaps_.observe(static_cast<std::uint64_t>(message->type), message->sequence);
  gaps_.count_into(report_.counters);
  if (!SequenceGaps::use(verdict)) return;
  Vector state(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) state(static_cast<Eigen::Index>(k)) = message->values[k];
  // Nothing genuine comes from beyond the plant's next instant (its timer may run a little
  // ahead of this controller's): a step past it is a forged or corrupted message.
  if (message->step > next_step_ + 1 || message->step < 0) {
    ++report_.counters["datagrams_rejected"];
    return;
  }
  if (message->type == AppMessageType::truth) {
    if (message->step < setup_.step_count) truths_.emplace(message->step, std::move(state));
    record_ready();
    return;
  }
  ++report_.counters["updates"];
  const TimeNs sampled = sampling_instant(setup_, loop_, message->step);
  const auto arrived = std::chrono::steady_clock::now();
  report_.timings[timing::sample_to_controller].add(
      std::chrono::duration_cast<std::chrono::nanoseconds>(arrived - clock_.to_steady(sampled))
          .count());
  if (last_update_arrival_) {
    report_.timings[timing::update_interval].add(
        std::chrono::duration_cast<std::chrono::nanoseconds>(arrived - *last_update_arrival_)
            .count());
  }
  last_update_arrival_ = arrived;
  if (message->step >= next_step_) {
    held_.push_back(*message);  // an update of step ν informs x̂[ν + 1] onwards
    return;
  }
  if (estimator_.offer(message->step, state)) ++report_.counters["updates_used"];
}

// The KPIs of every controlled step whose truth is in, in step order (LoopMetrics ignores
// steps outside the window).
void ControllerProcess::record_ready() {
  while (!pending_.empty()) {
    auto step = pending_.begin();
    const auto truth = truths_.find(step->first);
    if (truth == truths_.end()) {
      // A truth that never comes (lost) must not stall the rest: steps with a later truth in
      // go on without this one.
      if (truths_.empty() || truths_.rbegin()->first < step->first) return;
      ++report_.counters["truths_missing"];
      pending_.erase(step);
      continue;
    }
    const Pending& p = step->second;
    const Vector error = truth->second - p.estimate;
    LoopStepSample sample;
    sample.age = p.age;
    sample.mse = error_model_.mse(p.age);
    sample.nmse = error_model_.nmse(p.age);
    sample.estimation_error_sq = error.squaredNorm();
    sample.lqg_cost = lqg_stage_cost(model_.system.Q(), model_.system.R(), truth->second, p.input);
    metrics_.record(step->first, sample);
    ++report_.counters["steps_recorded"];
    truths_.erase(truths_.begin(), std::next(truth));
    pending_.erase(step);
  }
  if (next_step_ >= setup_.step_count && pending_.empty()) finish();
}

void ControllerProcess::finish() {
  if (finished_) return;
  finished_ = true;
  report_.counters["truths_missing"] += pending_.size();
  pending_.clear();
  spdlog::info("controller {}: done after step {}", loop_, next_step_ - 1);
  timer_.cancel();
  give_up_.cancel();
  done_();
}

ProcessReport ControllerProcess::report() const {
  ProcessReport report = report_;
  report.kpis = metrics_.means();
  return report;
}

}  // namespace ncsmac::testbed
