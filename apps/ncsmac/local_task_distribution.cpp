// The build without MPI: every run is this process's, on its threads.
#include <stdexcept>

#include "task_distribution.hpp"

namespace ncsmac::cli {
namespace {

class LocalTaskDistribution final : public TaskDistribution {
 public:
  bool coordinates() const override { return true; }
  experiment::RunSummary run(const std::vector<experiment::RunTask>& tasks, std::size_t threads,
                             const std::string&, const std::atomic<bool>& stop,
                             const experiment::TaskCallbacks& callbacks) override {
    return experiment::run_tasks(tasks, threads, stop, callbacks);
  }
  void serve(const std::vector<const sim::SimulationConfig*>&, std::size_t, const std::string&,
             const std::atomic<bool>&) override {
    throw std::logic_error("a process of its own has no coordinator to serve");
  }
};

}  // namespace

TaskDistribution& task_distribution() {
  static LocalTaskDistribution local;
  return local;
}

int end_task_distribution(int exit_status) { return exit_status; }

}  // namespace ncsmac::cli
