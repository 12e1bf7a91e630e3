#include "wakeup_thread.hpp"

#include <pthread.h>

#include <utility>

namespace ncsmac::radio {

WakeupThread::WakeupThread(std::mutex& mutex, const testbed::TestbedClock& clock,
                           NextWakeup next_wakeup, Fire fire)
    : mutex_(mutex), clock_(clock), next_wakeup_(std::move(next_wakeup)), fire_(std::move(fire)) {}

WakeupThread::~WakeupThread() {
  stop();
}

void WakeupThread::start() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = false;
  }
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void WakeupThread::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void WakeupThread::run() {
  // Named so that a per-thread CPU reading (bench/radio_nodes.py) tells it from the block's
  // own thread and from Python's.
  pthread_setname_np(pthread_self(), "ncsmac_wakeup");
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    const std::optional<TimeNs> wanted = next_wakeup_();
    if (!wanted) {
      wake_.wait(lock);
      continue;
    }
    const testbed::TestbedClock::SteadyTime due = clock_.to_steady(*wanted);
    if (std::chrono::steady_clock::now() < due) {
      // Woken early by notify() or spuriously: the loop re-reads the wakeup either way.
      wake_.wait_until(lock, due);
      continue;
    }
    // The clock is read with the mutex held, so `now` never decreases between the calls of
    // this thread and of the handlers into one machine (mac/time_contract.hpp).
    fire_(clock_.now(), *wanted);
  }
}

}  // namespace ncsmac::radio
