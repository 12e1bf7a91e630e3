// Named settings of the medium and the radios' timing (docs/calibration.md gives the reasons):
//   lab    calibrated to the paper's SDR lab: 802.15.4-like PHY (250 kbit/s, 192 µs preamble
//          and turnaround), data frames of about 3 ms, processing delay 0.5 ms + U[0, 1] ms
//          jitter, capture at 6 dB with node powers spread over 12 dB, no independent link
//          loss (collisions were the lab's losses), unsynchronised sampling phases
//   ideal  for theory checks: no loss, no jitter, no capture, no processing delay, control
//          frames of 1 µs, a data frame fills the rest of its slot (after the beacon or poll,
//          and for ADRA the ACK, that share it), aligned sampling phases
//   gmsk   the GNU Radio module's GMSK stack in virtual_air: 250 kbit/s, 576 µs of framing, no
//          turnaround, every frame its own airtime, capture at 10 dB within a 128 µs window,
//          equal powers, no deliberate delay, unsynchronised sampling phases
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim {

std::span<const std::string_view> preset_names();

// Sets the medium, timing and phase fields of `config` for `name` and the protocol it will run
// (its slot duration; under "ideal", how many control frames share a slot with a data frame);
// false for an unknown name.
bool apply_preset(std::string_view name, const mac::ProtocolSpec& protocol,
                  SimulationConfig& config);

}  // namespace ncsmac::sim
