// apply_preset sets what docs/calibration.md lists for "lab" and "ideal".
#include "ncsmac/sim/presets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/medium/medium.hpp"

namespace ncsmac::sim {
namespace {

constexpr DurationNs kSlot = 10 * kMillisecond;

mac::ProtocolSpec protocol(std::string name, DurationNs slot = kSlot) {
  mac::ProtocolSpec spec;
  spec.name = std::move(name);
  spec.slot_duration = slot;
  return spec;
}
const mac::ProtocolSpec kRoundRobin = protocol("round_robin");

TEST(Presets, NamesAreLabIdealAndGmsk) {
  const auto names = preset_names();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_NE(std::find(names.begin(), names.end(), "lab"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "ideal"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "gmsk"), names.end());
  SimulationConfig config;
  for (const std::string_view name : names) EXPECT_TRUE(apply_preset(name, kRoundRobin, config));
}

TEST(Presets, LabIsTheCalibratedTestbed) {
  SimulationConfig config;
  config.phases = PhaseMode::aligned;
  config.control_airtime = 5;
  ASSERT_TRUE(apply_preset("lab", kRoundRobin, config));
  const medium::MediumConfig& m = config.medium;
  EXPECT_EQ(m.bit_rate_bps, 250'000.0);
  EXPECT_EQ(m.preamble_ns, 192 * kMicrosecond);
  EXPECT_EQ(m.turnaround_ns, 192 * kMicrosecond);
  EXPECT_EQ(config.data_airtime, 3 * kMillisecond);
  EXPECT_FALSE(config.control_airtime.has_value());  // control frames: from their size
  EXPECT_EQ(config.processing_delay, 500 * kMicrosecond);
  EXPECT_EQ(config.processing_jitter, 1 * kMillisecond);
  EXPECT_TRUE(m.capture_enabled);
  EXPECT_EQ(m.capture_threshold_db, 6.0);
  EXPECT_EQ(m.default_link.rx_power_dbm, -60.0);
  EXPECT_EQ(config.rx_power_spread_db, 12.0);  // −60 dBm ± 6 dB
  // No independent link loss since commit 887abcb (docs/calibration.md says why).
  EXPECT_EQ(m.default_link.loss_probability, 0.0);
  EXPECT_FALSE(m.default_link.gilbert_elliott.has_value());
  EXPECT_EQ(config.phases, PhaseMode::random);
}

// The GNU Radio module's GMSK stack (docs/radios.md): a burst is 18 bytes of framing plus the
// frame at 250 kbit/s, so the medium's airtime must equal the PHY's 8·(18 + B)·sps / rate at
// virtual_air's 500 kS/s and 2 samples per symbol (phy_format.airtime_s), e.g. a 4-state data
// frame of 59 bytes: 77 bytes, 2.464 ms. Capture as measured through the channel mixer: 10 dB
// within the 4-byte preamble (128 µs).
TEST(Presets, GmskIsTheGnuRadioStack) {
  SimulationConfig config;
  config.data_airtime = 3 * kMillisecond;
  config.processing_delay = 7;
  ASSERT_TRUE(apply_preset("gmsk", kRoundRobin, config));
  const medium::MediumConfig& m = config.medium;
  const medium::Medium medium(m, 2, 1);
  const auto phy_airtime_ns = [](std::size_t bytes) {
    const double rate_hz = 500e3;
    const int samples_per_symbol = 2;
    return static_cast<DurationNs>(8.0 * static_cast<double>(18 + bytes) * samples_per_symbol /
                                   rate_hz * 1e9);
  };
  for (const std::size_t bytes : {14u, 28u, 35u, 59u, 68u}) {
    EXPECT_EQ(medium.airtime(bytes), phy_airtime_ns(bytes)) << bytes << " bytes";
  }
  EXPECT_EQ(medium.airtime(59), 2'464 * kMicrosecond);
  EXPECT_FALSE(config.data_airtime.has_value());  // every frame its own airtime
  EXPECT_FALSE(config.control_airtime.has_value());
  EXPECT_EQ(m.turnaround_ns, 0);
  EXPECT_TRUE(m.capture_enabled);
  EXPECT_EQ(m.capture_threshold_db, 10.0);
  EXPECT_EQ(medium.capture_window(), 128 * kMicrosecond);
  EXPECT_EQ(config.rx_power_spread_db, 0.0);
  EXPECT_EQ(config.processing_delay, 0);
  EXPECT_EQ(config.processing_jitter, 0);
  EXPECT_EQ(config.phases, PhaseMode::random);
}

// The lab preset keeps the whole 192 µs PHY overhead as its capture window.
TEST(Presets, LabCapturesWithinThePreamble) {
  SimulationConfig config;
  ASSERT_TRUE(apply_preset("lab", kRoundRobin, config));
  EXPECT_FALSE(config.medium.capture_window_ns.has_value());
  EXPECT_EQ(medium::Medium(config.medium, 2, 1).capture_window(), 192 * kMicrosecond);
}

// docs/calibration.md: control frames take their size's airtime under lab: beacon with a
// 20-slot schedule 68 B / 2.4 ms, poll 14 B / 0.64 ms, ACK 26 B / 1.0 ms (rounded in the docs:
// ±0.05 ms).
TEST(Presets, LabControlFrameAirtimesAreTheDocumentedOnes) {
  SimulationConfig config;
  ASSERT_TRUE(apply_preset("lab", kRoundRobin, config));
  const medium::Medium medium(config.medium, 2, 1);
  mac::Beacon beacon;
  beacon.frame_length_slots = 20;
  beacon.slot_duration_us = 10'000;
  beacon.schedule.assign(20, 1);
  const mac::Frame beacon_frame{mac::MacHeader{0, mac::gateway_address, mac::broadcast_address},
                                beacon};
  const mac::Frame poll_frame{mac::MacHeader{0, mac::gateway_address, mac::node_address(1)},
                              mac::Poll{1}};
  const mac::Frame ack_frame{mac::MacHeader{0, mac::gateway_address, mac::node_address(1)},
                             mac::Ack{1, 0, 0}};
  EXPECT_EQ(mac::encoded_size(beacon_frame), 68u);
  EXPECT_EQ(mac::encoded_size(poll_frame), 14u);
  EXPECT_EQ(mac::encoded_size(ack_frame), 26u);
  const auto ms = [&](const mac::Frame& f) { return to_milliseconds(medium.airtime(mac::encoded_size(f))); };
  EXPECT_NEAR(ms(beacon_frame), 2.4, 0.05);
  EXPECT_NEAR(ms(poll_frame), 0.64, 0.005);
  EXPECT_NEAR(ms(ack_frame), 1.0, 0.05);
}

TEST(Presets, IdealIsForTheoryChecks) {
  for (const DurationNs slot : {kSlot, 20 * kMillisecond}) {
    SimulationConfig config;
    config.processing_delay = 7;
    config.processing_jitter = 9;
    config.rx_power_spread_db = 3;
    ASSERT_TRUE(apply_preset("ideal", protocol("pmef", slot), config));
    const medium::MediumConfig& m = config.medium;
    EXPECT_EQ(m.preamble_ns, 0);
    EXPECT_EQ(m.turnaround_ns, 0);
    EXPECT_FALSE(m.capture_enabled);
    EXPECT_EQ(m.default_link.loss_probability, 0.0);
    EXPECT_EQ(config.rx_power_spread_db, 0.0);
    EXPECT_EQ(config.control_airtime, 1 * kMicrosecond);
    EXPECT_EQ(config.data_airtime, slot - 1 * kMicrosecond);  // a poll and data fill a slot
    EXPECT_EQ(config.processing_delay, 0);
    EXPECT_EQ(config.processing_jitter, 0);
    EXPECT_EQ(config.phases, PhaseMode::aligned);
  }
}

// Under ideal a data frame fills what the control frames sharing its slot leave: the beacon
// (or poll) and, for ADRA, the ACK of a frame's last slot, which would otherwise push the next
// beacon 1 µs late (docs/calibration.md).
TEST(Presets, IdealLeavesRoomForEveryControlFrameOfTheSlot) {
  for (const char* name : {"aloha", "slotted_aloha", "round_robin", "mef", "wifresh", "pmef"}) {
    SimulationConfig config;
    ASSERT_TRUE(apply_preset("ideal", protocol(name), config));
    EXPECT_EQ(config.data_airtime, kSlot - 1 * kMicrosecond) << name;
  }
  SimulationConfig adra;
  ASSERT_TRUE(apply_preset("ideal", protocol("adra"), adra));
  EXPECT_EQ(adra.data_airtime, kSlot - 2 * kMicrosecond);
  SimulationConfig lab;
  ASSERT_TRUE(apply_preset("lab", protocol("adra"), lab));
  EXPECT_EQ(lab.data_airtime, 3 * kMillisecond);
}

TEST(Presets, LabAfterIdealResetsEverything) {
  SimulationConfig config;
  ASSERT_TRUE(apply_preset("ideal", kRoundRobin, config));
  ASSERT_TRUE(apply_preset("lab", kRoundRobin, config));
  EXPECT_FALSE(config.control_airtime.has_value());
  EXPECT_EQ(config.data_airtime, 3 * kMillisecond);
  EXPECT_EQ(config.medium.preamble_ns, 192 * kMicrosecond);
}

TEST(Presets, UnknownNameChangesNothing) {
  SimulationConfig config;
  config.processing_delay = 42;
  config.medium.preamble_ns = 17;
  EXPECT_FALSE(apply_preset("fast", kRoundRobin, config));
  EXPECT_FALSE(apply_preset("", kRoundRobin, config));
  EXPECT_EQ(config.processing_delay, 42);
  EXPECT_EQ(config.medium.preamble_ns, 17);
}

}  // namespace
}  // namespace ncsmac::sim
