// Progress lines: bar, counts, elapsed time and an ETA scaled from the elapsed time.
#include "ncsmac/experiment/progress_text.hpp"

#include <gtest/gtest.h>

namespace ncsmac::experiment {
namespace {

TEST(ProgressText, BarCountsAndEta) {
  EXPECT_EQ(progress_text(5, 20, 10.0, true),
            "[#####---------------]  25 %  5/20 repetitions  10 s elapsed, ETA 30 s");
  EXPECT_EQ(progress_text(0, 20, 0.5, false), "progress:   0 %  0/20 repetitions  1 s elapsed, ETA ?");
  EXPECT_EQ(progress_text(20, 20, 75.0, false), "progress: 100 %  20/20 repetitions  1 min 15 s elapsed, done");
}

TEST(ProgressText, Durations) {
  EXPECT_EQ(duration_text(0.2), "0 s");
  EXPECT_EQ(duration_text(59.4), "59 s");
  EXPECT_EQ(duration_text(185), "3 min 05 s");
  EXPECT_EQ(duration_text(3720), "1 h 02 min");
  EXPECT_EQ(duration_text(-3), "0 s");
}

}  // namespace
}  // namespace ncsmac::experiment
