#include "child_processes.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace ncsmac::cli {

ChildProcesses::~ChildProcesses() {
  stop_all(std::chrono::milliseconds(2000));
}

std::size_t ChildProcesses::start(const std::string& name, const std::string& program,
                                  const std::vector<std::string>& arguments) {
  std::vector<std::string> args{program};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ);
  if (error != 0)
    throw std::runtime_error(fmt::format("cannot start {} ({}): error {}", name, program, error));
  children_.push_back(Child{name, pid, true, 0});
  return children_.size() - 1;
}

void ChildProcesses::poll() {
  for (Child& child : children_) {
    if (!child.running) continue;
    int status = 0;
    if (waitpid(child.pid, &status, WNOHANG) == child.pid) {
      child.running = false;
      child.status = status;
    }
  }
}

const Child* ChildProcesses::failed() const {
  for (const Child& child : children_) {
    if (!child.running && child.status != 0) return &child;
  }
  return nullptr;
}

void ChildProcesses::stop_all(std::chrono::milliseconds grace) {
  for (const Child& child : children_) {
    if (child.running) kill(child.pid, SIGTERM);
  }
  const auto until = std::chrono::steady_clock::now() + grace;
  for (;;) {
    poll();
    bool any = false;
    for (const Child& child : children_) any = any || child.running;
    if (!any) return;
    if (std::chrono::steady_clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (Child& child : children_) {
    if (!child.running) continue;
    kill(child.pid, SIGKILL);
    waitpid(child.pid, &child.status, 0);
    child.running = false;
  }
}

std::string own_executable() {
  std::string path(4096, '\0');
  const ssize_t length = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (length <= 0) throw std::runtime_error("cannot find this program's path (/proc/self/exe)");
  path.resize(static_cast<std::size_t>(length));
  return path;
}

}  // namespace ncsmac::cli
