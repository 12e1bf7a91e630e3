// apply_preset sets what docs/calibration.md lists for "lab" and "ideal".
#include "ncsmac/sim/presets.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace ncsmac::sim {
namespace {

constexpr DurationNs kSlot = 10 * kMillisecond;

TEST(Presets, NamesAreLabAndIdeal) {
  const auto names = preset_names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_NE(std::find(names.begin(), names.end(), "lab"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "ideal"), names.end());
  SimulationConfig config;
  for (const std::string_view name : names) EXPECT_TRUE(apply_preset(name, kSlot, config));
}

TEST(Presets, LabIsTheCalibratedTestbed) {
  SimulationConfig config;
  config.phases = PhaseMode::aligned;
  config.control_airtime = 5;
  ASSERT_TRUE(apply_preset("lab", kSlot, config));
  const medium::MediumConfig& m = config.medium;
  EXPECT_EQ(m.bit_rate_bps, 250'000.0);
  EXPECT_EQ(m.preamble_ns, 192 * kMicrosecond);
  EXPECT_EQ(m.turnaround_ns, 192 * kMicrosecond);
  EXPECT_EQ(config.data_airtime, 3 * kMillisecond);
  EXPECT_FALSE(config.control_airtime.has_value());  // control frames: from their size
  EXPECT_EQ(config.processing_delay, 500 * kMicrosecond);
  EXPECT_EQ(config.processing_jitter, 3 * kMillisecond);
  EXPECT_TRUE(m.capture_enabled);
  EXPECT_EQ(m.capture_threshold_db, 6.0);
  EXPECT_EQ(m.default_link.rx_power_dbm, -60.0);
  EXPECT_EQ(config.rx_power_spread_db, 12.0);  // −60 dBm ± 6 dB
  // No independent link loss since commit 887abcb (docs/calibration.md says why).
  EXPECT_EQ(m.default_link.loss_probability, 0.0);
  EXPECT_FALSE(m.default_link.gilbert_elliott.has_value());
  EXPECT_EQ(config.phases, PhaseMode::random);
}

TEST(Presets, IdealIsForTheoryChecks) {
  for (const DurationNs slot : {kSlot, 20 * kMillisecond}) {
    SimulationConfig config;
    config.processing_delay = 7;
    config.processing_jitter = 9;
    config.rx_power_spread_db = 3;
    ASSERT_TRUE(apply_preset("ideal", slot, config));
    const medium::MediumConfig& m = config.medium;
    EXPECT_EQ(m.preamble_ns, 0);
    EXPECT_EQ(m.turnaround_ns, 0);
    EXPECT_FALSE(m.capture_enabled);
    EXPECT_EQ(m.default_link.loss_probability, 0.0);
    EXPECT_EQ(config.rx_power_spread_db, 0.0);
    EXPECT_EQ(config.control_airtime, 1 * kMicrosecond);
    EXPECT_EQ(config.data_airtime, slot - 1 * kMicrosecond);  // a beacon and data fill a slot
    EXPECT_EQ(config.processing_delay, 0);
    EXPECT_EQ(config.processing_jitter, 0);
    EXPECT_EQ(config.phases, PhaseMode::aligned);
  }
}

TEST(Presets, LabAfterIdealResetsEverything) {
  SimulationConfig config;
  ASSERT_TRUE(apply_preset("ideal", kSlot, config));
  ASSERT_TRUE(apply_preset("lab", kSlot, config));
  EXPECT_FALSE(config.control_airtime.has_value());
  EXPECT_EQ(config.data_airtime, 3 * kMillisecond);
  EXPECT_EQ(config.medium.preamble_ns, 192 * kMicrosecond);
}

TEST(Presets, UnknownNameChangesNothing) {
  SimulationConfig config;
  config.processing_delay = 42;
  config.medium.preamble_ns = 17;
  EXPECT_FALSE(apply_preset("fast", kSlot, config));
  EXPECT_FALSE(apply_preset("", kSlot, config));
  EXPECT_EQ(config.processing_delay, 42);
  EXPECT_EQ(config.medium.preamble_ns, 17);
}

}  // namespace
}  // namespace ncsmac::sim
