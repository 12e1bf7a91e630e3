// Kpi: its reader's kind, the value as a double, joining lists and looking a KPI up by name.
#include "ncsmac/core/kpi.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>

namespace ncsmac {
namespace {

struct Sample {
  double share = 0;
  std::int64_t frames = 0;
};

constexpr std::array<Kpi<Sample>, 1> kShare = {{
    {"share", "1", "a share", [](const Sample& s) { return s.share; }},
}};
constexpr std::array<Kpi<Sample>, 1> kFrames = {{
    {"frames", "frames", "a count", [](const Sample& s) { return s.frames; }},
}};
constexpr auto kBoth = joined(kShare, kFrames);

TEST(Kpi, AReaderReturningAnIntegerIsACountAndADoubleIsReal) {
  static_assert(!kShare[0].is_count());
  static_assert(kFrames[0].is_count());
  const Sample sample{0.25, 7};
  EXPECT_EQ(kShare[0].number(sample), 0.25);
  EXPECT_EQ(kFrames[0].number(sample), 7.0);
}

TEST(Kpi, JoinedKeepsTheOrderOfBothLists) {
  static_assert(kBoth.size() == 2);
  EXPECT_EQ(kBoth[0].name, "share");
  EXPECT_EQ(kBoth[1].name, "frames");
  EXPECT_EQ(kBoth[1].unit, "frames");
  EXPECT_EQ(kBoth[1].number(Sample{0, 3}), 3.0);
}

TEST(Kpi, KpiNamedFindsTheKpiAndRefusesAnUnknownName) {
  constexpr const Kpi<Sample>& frames = kpi_named(kBoth, "frames");
  static_assert(frames.is_count());
  EXPECT_EQ(&frames, &kBoth[1]);
  EXPECT_THROW(kpi_named(kBoth, "bytes"), std::invalid_argument);
}

}  // namespace
}  // namespace ncsmac
