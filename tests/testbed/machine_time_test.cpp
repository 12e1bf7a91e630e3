// MachineTime: the instant a testbed process hands its MAC machine never decreases, and is
// each event's own instant whenever that keeps it so.
#include "ncsmac/testbed/machine_time.hpp"

#include <gtest/gtest.h>

namespace ncsmac::testbed {
namespace {

// A timer for 10 ms fires; a frame that ended at 9.9 ms is read after it; then a frame that
// ended at 10.2 ms: the machine sees 10, 10, 10.2 ms.
TEST(MachineTime, AnEventReadAfterALaterOneTakesTheLaterInstant) {
  MachineTime time;
  EXPECT_EQ(time.at(10 * kMillisecond), 10 * kMillisecond);
  EXPECT_EQ(time.at(9'900 * kMicrosecond), 10 * kMillisecond);
  EXPECT_EQ(time.at(10'200 * kMicrosecond), 10'200 * kMicrosecond);
  EXPECT_EQ(time.latest(), 10'200 * kMicrosecond);
}

}  // namespace
}  // namespace ncsmac::testbed
