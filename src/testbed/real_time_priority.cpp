#include "ncsmac/testbed/real_time_priority.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace ncsmac::testbed {

void set_real_time_priority(int priority) {
  if (priority == 0) return;
  if (priority < 1 || priority > 99)
    throw std::invalid_argument(fmt::format("real-time priority {}: allowed is 0..99", priority));
  sched_param param{};
  param.sched_priority = priority;
  // pid 0: the calling process (a testbed process is single-threaded when it sets this).
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    throw std::system_error(errno, std::generic_category(),
                            fmt::format("SCHED_FIFO at priority {}", priority));
  }
}

}  // namespace ncsmac::testbed
