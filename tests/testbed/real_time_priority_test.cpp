#include "ncsmac/testbed/real_time_priority.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <stdexcept>

namespace ncsmac::testbed {
namespace {

// Priority 0 leaves the process as it is (the default of every testbed process); the test
// never asks for SCHED_FIFO itself, which would change the test runner's scheduling.
TEST(RealTimePriority, ZeroLeavesTheSchedulerAlone) {
  const int before = sched_getscheduler(0);
  set_real_time_priority(0);
  EXPECT_EQ(sched_getscheduler(0), before);
}

TEST(RealTimePriority, OutsideOneToNinetyNineIsRefused) {
  EXPECT_THROW(set_real_time_priority(-1), std::invalid_argument);
  EXPECT_THROW(set_real_time_priority(100), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac::testbed
