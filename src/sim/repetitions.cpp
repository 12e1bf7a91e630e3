#include "ncsmac/sim/repetitions.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::sim {

std::vector<RunResult> run_repetitions(const SimulationConfig& config, std::size_t repetitions,
                                       std::size_t threads, const ProgressCallback& progress) {
  std::vector<RunResult> results(repetitions);
  if (repetitions == 0) return results;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, repetitions);
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::size_t finished = 0;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t r = next++; r < repetitions; r = next++) {
      try {
        results[r] = simulate(config, r);
      } catch (...) {
        const std::lock_guard guard(lock);
        if (!failure) failure = std::current_exception();
      }
      const std::lock_guard guard(lock);
      ++finished;
      if (progress) progress(finished, repetitions);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace ncsmac::sim
