#include "ncsmac/sim/presets.hpp"

#include <array>

#include "ncsmac/mac/protocol_registry.hpp"

namespace ncsmac::sim {
namespace {

constexpr std::array<std::string_view, 3> kPresets = {"lab", "ideal", "gmsk"};

// The control frames that can share one slot with a data frame: the beacon of a frame's first
// slot or the poll that asks for the data, and for ADRA also the ACK that answers it (in a
// frame's last slot the ACK ends just as the next beacon is due).
DurationNs control_frames_per_slot(const mac::ProtocolSpec& protocol) {
  const mac::ProtocolInfo* info = mac::find_protocol(protocol.name);
  return info != nullptr && info->mechanism == mac::Mechanism::adra ? 2 : 1;
}

}  // namespace

std::span<const std::string_view> preset_names() { return kPresets; }

bool apply_preset(std::string_view name, const mac::ProtocolSpec& protocol,
                  SimulationConfig& config) {
  medium::MediumConfig& m = config.medium;
  if (name == "lab") {
    m = medium::MediumConfig{};
    m.bit_rate_bps = 250'000.0;
    m.preamble_ns = 192 * kMicrosecond;
    m.turnaround_ns = 192 * kMicrosecond;
    m.capture_enabled = true;
    m.capture_threshold_db = 6.0;
    m.default_link.rx_power_dbm = -60.0;
    m.default_link.loss_probability = 0.0;
    config.rx_power_spread_db = 12.0;
    config.data_airtime = 3 * kMillisecond;
    config.control_airtime.reset();
    config.processing_delay = 500 * kMicrosecond;
    config.processing_jitter = 1 * kMillisecond;
    config.phases = PhaseMode::random;
    return true;
  }
  if (name == "ideal") {
    m = medium::MediumConfig{};
    m.preamble_ns = 0;
    m.turnaround_ns = 0;
    m.capture_enabled = false;
    m.default_link.loss_probability = 0.0;
    config.rx_power_spread_db = 0.0;
    config.control_airtime = 1 * kMicrosecond;
    config.data_airtime =
        protocol.slot_duration - control_frames_per_slot(protocol) * *config.control_airtime;
    config.processing_delay = 0;
    config.processing_jitter = 0;
    config.phases = PhaseMode::aligned;
    return true;
  }
  if (name == "gmsk") {
    // The GNU Radio module's GMSK stack as virtual_air runs it (docs/radios.md): 250 kbit/s,
    // 18 bytes of framing per burst (preamble 4, access code 8, length twice 4, tail 2) at
    // 32 µs a byte, so every frame's airtime is the PHY's own; no turnaround (the channel
    // mixer's half duplex is the burst itself). Capture as measured through the channel mixer
    // (docs/calibration.md): 10 dB, and only within the 4-byte preamble before the access code.
    // Every link at the same power (virtual_air's 0 dB links), no deliberate delay.
    m = medium::MediumConfig{};
    m.bit_rate_bps = 250'000.0;
    m.preamble_ns = 18 * 32 * kMicrosecond;
    m.turnaround_ns = 0;
    m.capture_enabled = true;
    m.capture_threshold_db = 10.0;
    m.capture_window_ns = 4 * 32 * kMicrosecond;
    m.default_link.rx_power_dbm = -60.0;
    m.default_link.loss_probability = 0.0;
    config.rx_power_spread_db = 0.0;
    config.data_airtime.reset();
    config.control_airtime.reset();
    config.processing_delay = 0;
    config.processing_jitter = 0;
    config.phases = PhaseMode::random;
    return true;
  }
  return false;
}

}  // namespace ncsmac::sim
