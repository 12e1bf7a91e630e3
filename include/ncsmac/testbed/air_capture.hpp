// The air's capture of one frame, version 1 (docs/testbed.md, "Capture"): the packet the air
// writes to its pcap file (LINKTYPE_USER0) for every frame at its end. A small header of the
// testbed's own, then the frame's wire-format bytes unchanged (docs/wire-format.md).
// Little-endian:
//
//   offset  size  field
//        0     1  capture version, 1
//        1     1  outcome (virtual_air.hpp's AirOutcome: 1 delivered .. 5 half_duplex)
//        2     2  sender radio (0 the gateway, i loop i's node)
//        4     8  airtime, scenario ns (i64)
//       12     2  R, how many radios decoded the frame
//       14   2·R  those radios, ascending
//   14 + 2R       the frame (mac::encode)
//
// The record's timestamp is the frame's start on the air: scenario ns since the run's epoch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ncsmac/testbed/virtual_air.hpp"

namespace ncsmac::testbed {

inline constexpr std::uint8_t air_capture_version = 1;
inline constexpr std::size_t air_capture_header_bytes = 14;  // without the receivers

// The capture packet of `record`; std::invalid_argument when the frame does not encode.
std::vector<std::uint8_t> encode_capture(const AirFrameRecord& record);

}  // namespace ncsmac::testbed
