// Where `ncsmac run` simulates its (point, repetition) tasks: on this process's threads, or,
// when the process is one rank of an MPI job of several (`mpirun -np K ncsmac run ...`,
// docs/mpi.md), spread over the ranks. The run command sees only this interface: it asks
// whether this process coordinates the run (reads and writes the store, prints, reports) and
// then either runs the tasks, with the contract of experiment::run_tasks, or serves as a
// worker. Two implementations exist and the build links one: local_task_distribution.cpp
// (without MPI) and mpi_task_distribution.cpp (NCSMAC_MPI).
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "ncsmac/experiment/task_runner.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::cli {

class TaskDistribution {
 public:
  virtual ~TaskDistribution() = default;
  // True in the one process that owns the run; false in a worker.
  virtual bool coordinates() const = 0;
  // Coordinator: runs `tasks` with experiment::run_tasks' contract (callbacks on the calling
  // thread, a stop keeps finished work and abandons the running tasks everywhere).
  // `scenario_identity` (the scenario's hash) is what every worker must have read too.
  virtual experiment::RunSummary run(const std::vector<experiment::RunTask>& tasks, std::size_t threads,
                                     const std::string& scenario_identity, const std::atomic<bool>& stop,
                                     const experiment::TaskCallbacks& callbacks) = 0;
  // Worker: simulates what the coordinator hands out, configs[point] for a point (nullptr: the
  // point is invalid), on `threads` threads, until it has no more or the run stops.
  virtual void serve(const std::vector<const sim::SimulationConfig*>& configs, std::size_t threads,
                     const std::string& scenario_identity, const std::atomic<bool>& stop) = 0;
};

// This process's distribution, decided at the first call: MPI's when it was started by an MPI
// launcher with more than one rank, else its threads.
TaskDistribution& task_distribution();

// What main() returns for a command that ended with `exit_status`. Ends MPI when the process
// started it: normally, once every rank of a distributed run has finished its part;
// otherwise (an error on one rank before the ranks agreed to end) the whole MPI job, so that
// no rank waits for one that has left.
int end_task_distribution(int exit_status);

}  // namespace ncsmac::cli
