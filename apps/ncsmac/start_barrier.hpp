// The orchestrator's start barrier (ncsmac testbed): every process of a repetition loads its
// scenario first, then says it is ready by a file in the barrier's directory and waits there
// for the epoch, which the orchestrator writes once all are ready. Starting 2 + 3N processes
// on a loaded machine takes seconds; with an epoch fixed beforehand the last ones to start
// found their first sampling instants long past.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

namespace ncsmac::cli {

class StartBarrier {
 public:
  explicit StartBarrier(std::filesystem::path directory) : directory_(std::move(directory)) {}

  // A process: process `name` (unique in the run) is ready.
  void announce_ready(const std::string& name) const;
  // A process: the epoch (steady-clock ns), once written; std::runtime_error naming the file
  // after `timeout` without one, or for a file that does not hold one number.
  std::int64_t await_epoch(std::chrono::milliseconds timeout) const;

  // The orchestrator: how many processes have announced themselves.
  std::size_t ready_count() const;
  // The orchestrator: every waiting process starts its clock from `epoch_ns`.
  void publish_epoch(std::int64_t epoch_ns) const;

 private:
  std::filesystem::path epoch_file() const { return directory_ / "epoch"; }
  std::filesystem::path directory_;
};

}  // namespace ncsmac::cli
