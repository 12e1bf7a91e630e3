#include "ncsmac/testbed/plant_process.hpp"

#include <spdlog/spdlog.h>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::testbed {

PlantProcess::PlantProcess(asio::io_context& io, const TestbedSetup& setup,
                           const TestbedClock& clock, const PortLayout& ports,
                           const asio::ip::address& address, mac::LoopId loop,
                           std::function<void()> done)
    : setup_(setup),
      clock_(clock),
      ports_(ports),
      loop_(loop),
      done_(std::move(done)),
      // The simulator's plant: its noise stream and x[0] = 0.
      plant_(setup.loop(loop).system,
             NoiseStream(setup.seed, loop, setup.repetition),
             Vector::Zero(setup.loop(loop).system.state_dim())),
      applied_(Vector::Zero(setup.loop(loop).system.input_dim())),
      socket_(io, address, ports.plant(loop),
              [this](std::span<const std::uint8_t> d) { on_datagram(d); }),
      timer_(io, clock, report_.timings[timing::timer_lateness],
             [this](TimeNs instant) { on_instant(instant); }) {
  report_.role = "plant";
  report_.loop = loop;
  for (const char* counter :
       {"inputs_applied", "inputs_missed", "inputs_late", "datagrams_rejected"}) {
    report_.counters[counter] = 0;
  }
  gaps_.count_into(report_.counters);
}

void PlantProcess::start() {
  timer_.arm(sampling_instant(setup_, loop_, 0));
}

void PlantProcess::on_instant(TimeNs) {
  const Step t = next_step_;
  if (t > 0) {
    // u[t − 1], or the actuation rule: hold the last applied input.
    const auto input = received_.find(t - 1);
    if (input != received_.end()) {
      applied_ = input->second;
      ++report_.counters["inputs_applied"];
    } else {
      ++report_.counters["inputs_missed"];
    }
    received_.erase(received_.begin(), received_.upper_bound(t - 1));
    plant_.advance(applied_);
  }
  AppMessage message;
  message.loop_id = loop_;
  message.step = t;
  message.sent_ns = clock_.now();
  const Vector& x = plant_.state();
  message.values.assign(x.data(), x.data() + x.size());
  message.type = AppMessageType::sample;
  message.sequence = sample_sequence_++;
  socket_.send(ports_.radio(loop_), encode(message));
  message.type = AppMessageType::truth;
  message.sequence = truth_sequence_++;
  socket_.send(ports_.controller(loop_), encode(message));
  next_step_ = t + 1;
  if (next_step_ >= setup_.step_count) {
    spdlog::info("plant {}: sent step {}, done", loop_, t);
    done_();
    return;
  }
  timer_.arm(sampling_instant(setup_, loop_, next_step_));
}

void PlantProcess::on_datagram(std::span<const std::uint8_t> datagram) {
  const AppDecodeResult decoded = decode_app_message(datagram);
  const auto* message = std::get_if<AppMessage>(&decoded);
  const Eigen::Index m = applied_.size();
  if (message == nullptr || message->type != AppMessageType::input || message->loop_id != loop_ ||
      static_cast<Eigen::Index>(message->values.size()) != m) {
    ++report_.counters["datagrams_rejected"];
    return;
  }
  const SequenceVerdict verdict =
      gaps_.observe(static_cast<std::uint64_t>(message->type), message->sequence);
  gaps_.count_into(report_.counters);
  if (!SequenceGaps::use(verdict)) return;
  // The instant that applies u[s] is s + 1; next_step_ is the next instant.
  if (message->step < next_step_ - 1) {
    ++report_.counters["inputs_late"];
    return;
  }
  if (message->step > next_step_ + 1 || message->step >= setup_.step_count) {
    ++report_.counters["datagrams_rejected"];  // not from a controller on this loop's instants
    return;
  }
  Vector u(m);
  for (Eigen::Index k = 0; k < m; ++k) u(k) = message->values[static_cast<std::size_t>(k)];
  received_.insert_or_assign(message->step, std::move(u));
}

ProcessReport PlantProcess::report() const {
  return report_;
}

}  // namespace ncsmac::testbed
