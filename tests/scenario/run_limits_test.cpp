// The limits on a run scenario's size and the estimates ncsmac run prints and checks.
#include "ncsmac/scenario/run_limits.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace ncsmac {
namespace {

TEST(RunLimits, LoopStepsOfAbsurdInputsStayFinite) {
  EXPECT_EQ(loop_steps(15, 3000.0, 20), 900'000.0);
  // 65534 loops × 1e14 steps × 1e5 repetitions overflows 64 bits but not a double.
  const double huge = loop_steps(65534, 1e14, 100'000);
  EXPECT_TRUE(std::isfinite(huge));
  EXPECT_GT(huge, kMaxLoopStepsPerRepetition);
}

// The estimate against stores ncsmac wrote (pMEF, 2 s runs, page count × page size after a
// checkpoint, less the ~100 kB of an empty store): 1000 repetitions of N = 2 took 0.29 MB,
// of N = 15 1.52 MB; 200 repetitions of N = 2 with one traced scalar loop (200 steps) 1.69 MB.
// The estimate may be above (it refuses what cannot fit) but not by more than 2×.
TEST(RunLimits, StoreEstimateIsAtLeastAndAtMostTwiceWhatStoresTook) {
  const struct {
    std::size_t loops, repetitions, traced;
    Step steps;
    double measured_bytes;
  } cases[] = {{2, 1000, 0, 0, 0.29e6}, {15, 1000, 0, 0, 1.52e6}, {2, 200, 1, 200, 1.69e6}};
  for (const auto& c : cases) {
    const double estimate = estimated_store_bytes(c.loops, c.repetitions, c.traced, c.steps, 3);
    EXPECT_GE(estimate, c.measured_bytes) << c.loops << " loops";
    EXPECT_LE(estimate, 2 * c.measured_bytes) << c.loops << " loops";
  }
}

TEST(RunLimits, TextsOfWorkAndBytes) {
  EXPECT_EQ(work_text(1e14), "1e+14");
  EXPECT_EQ(work_text(123456789.0), "1.23e+08");
  EXPECT_EQ(bytes_text(512), "512 B");
  EXPECT_EQ(bytes_text(2.5e6), "2.5 MB");
  EXPECT_EQ(bytes_text(3.25e9), "3.2 GB");
}

}  // namespace
}  // namespace ncsmac
