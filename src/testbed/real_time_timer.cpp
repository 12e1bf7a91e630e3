#include "ncsmac/testbed/real_time_timer.hpp"

namespace ncsmac::testbed {

RealTimeTimer::RealTimeTimer(asio::io_context& io, const TestbedClock& clock,
                             TimingSamples& lateness, Handler handler)
    : timer_(io), clock_(clock), lateness_(lateness), handler_(std::move(handler)) {}

void RealTimeTimer::arm(TimeNs at) {
  if (armed_ == at) return;
  armed_ = at;
  const std::uint64_t generation = ++generation_;
  const TestbedClock::SteadyTime wanted = clock_.to_steady(at);
  timer_.expires_at(wanted);
  timer_.async_wait([this, generation, wanted](std::error_code error) {
    if (error || generation != generation_) return;  // cancelled or re-armed
    const auto fired = std::chrono::steady_clock::now();
    lateness_.add(std::chrono::duration_cast<std::chrono::nanoseconds>(fired - wanted).count());
    armed_.reset();
    handler_(clock_.to_scenario(fired));
  });
}

void RealTimeTimer::cancel() {
  ++generation_;
  armed_.reset();
  timer_.cancel();
}

}  // namespace ncsmac::testbed
