#include "start_barrier.hpp"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace ncsmac::cli {
namespace fs = std::filesystem;

void StartBarrier::announce_ready(const std::string& name) const {
  std::ofstream out(directory_ / ("ready." + name));
  if (!out)
    throw std::runtime_error(fmt::format("{}: cannot write the ready file of {}",
                                         directory_.string(), name));
}

std::int64_t StartBarrier::await_epoch(std::chrono::milliseconds timeout) const {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  std::error_code error;
  while (!fs::exists(epoch_file(), error)) {
    if (std::chrono::steady_clock::now() > give_up) {
      throw std::runtime_error(fmt::format("{}: no epoch after {} s (the orchestrator writes it "
                                           "once every process is ready)",
                                           epoch_file().string(), timeout.count() / 1000));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::ifstream in(epoch_file());
  std::int64_t epoch = 0;
  if (!(in >> epoch) || epoch <= 0)
    throw std::runtime_error(fmt::format("{}: not an epoch in steady-clock ns", epoch_file().string()));
  return epoch;
}

std::size_t StartBarrier::ready_count() const {
  std::size_t count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_)) {
    if (entry.path().filename().string().starts_with("ready.")) ++count;
  }
  return count;
}

void StartBarrier::publish_epoch(std::int64_t epoch_ns) const {
  // Written beside, then renamed: a process never reads half a number.
  const fs::path partial = directory_ / "epoch.part";
  {
    std::ofstream out(partial);
    out << epoch_ns << '\n';
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write the epoch", partial.string()));
  }
  fs::rename(partial, epoch_file());
}

}  // namespace ncsmac::cli
