#include "ncsmac/testbed/real_time_timer.hpp"

#include <limits>
#include <stdexcept>

namespace ncsmac::testbed {
namespace {

std::chrono::nanoseconds g_spin_margin{0};
TimeNs g_measured_until = std::numeric_limits<TimeNs>::max();

}  // namespace

void RealTimeTimer::set_measured_until(TimeNs end) {
  g_measured_until = end;
}

void RealTimeTimer::set_spin_margin(std::int64_t real_ns) {
  if (real_ns < 0) throw std::invalid_argument("spin margin below 0");
  g_spin_margin = std::chrono::nanoseconds(real_ns);
}

RealTimeTimer::RealTimeTimer(asio::io_context& io, const TestbedClock& clock,
                             TimingSamples& lateness, Handler handler)
    : timer_(io), clock_(clock), lateness_(lateness), handler_(std::move(handler)) {}

void RealTimeTimer::arm(TimeNs at) {
  if (armed_ == at) return;
  armed_ = at;
  const std::uint64_t generation = ++generation_;
  const TestbedClock::SteadyTime wanted = clock_.to_steady(at);
  timer_.expires_at(wanted - g_spin_margin);
  timer_.async_wait([this, generation, wanted, at](std::error_code error) {
    if (error || generation != generation_) return;  // cancelled or re-armed
    auto fired = std::chrono::steady_clock::now();
    while (fired < wanted) fired = std::chrono::steady_clock::now();
    if (at < g_measured_until)
      lateness_.add(std::chrono::duration_cast<std::chrono::nanoseconds>(fired - wanted).count());
    armed_.reset();
    handler_(at);
  });
}

void RealTimeTimer::cancel() {
  ++generation_;
  armed_.reset();
  timer_.cancel();
}

}  // namespace ncsmac::testbed
