// The testbed orchestrator's children: started with posix_spawn (this program, a subcommand
// and its arguments), polled for their exit, and stopped by SIGTERM (SIGKILL after a grace
// period for one that does not stop).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace ncsmac::cli {

struct Child {
  std::string name;  // "plant 3", for messages
  pid_t pid = -1;
  bool running = false;
  int status = 0;  // the wait status once it ended
};

class ChildProcesses {
 public:
  ChildProcesses() = default;
  ChildProcesses(const ChildProcesses&) = delete;
  ChildProcesses& operator=(const ChildProcesses&) = delete;
  // Stops whatever still runs.
  ~ChildProcesses();

  // Starts `program` with `arguments` (argv[1..]); std::runtime_error naming `name` if it
  // cannot. Returns its index.
  std::size_t start(const std::string& name, const std::string& program,
                    const std::vector<std::string>& arguments);
  // Notes which children ended, without blocking.
  void poll();
  bool running(std::size_t index) const { return children_[index].running; }
  // A child that ended with a status other than 0, or nullptr.
  const Child* failed() const;
  // SIGTERM to every running child, then waits up to `grace` for all, then SIGKILL.
  void stop_all(std::chrono::milliseconds grace);
  const std::vector<Child>& children() const { return children_; }

 private:
  std::vector<Child> children_;
};

// This program's own path (/proc/self/exe), to start its subcommands.
std::string own_executable();

}  // namespace ncsmac::cli
