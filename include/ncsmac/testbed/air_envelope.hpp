// The air envelope, version 2 (docs/app-protocol.md, "Air envelope"): how a radio or the
// gateway hands a frame to the virtual air, and how the air hands a decoded frame to a
// receiver. The frame inside is the project's wire format (mac/wire_format.hpp), unchanged,
// so the GNU Radio stack can take the air's place behind the same sockets.
//
// Every envelope carries a time on the testbed's shared clock, as an SDR's samples carry
// hardware timestamps: to the air, the instant the frame is to go on the air (a timed
// transmission, like UHD's tx_time); from the air, the instant the frame ended on the air
// (like UHD's rx_time). The host's scheduling delays then move a frame only when they exceed
// the lead time the sender gave it.
//
// Little-endian; a 38-byte header (magic "NCAR", version, direction, radio, sequence, airtime,
// added delay, time, frame length) and the frame's bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/decode_result.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::testbed {

inline constexpr std::uint8_t air_envelope_version = 2;
inline constexpr std::size_t air_header_bytes = 38;

enum class AirDirection : std::uint8_t {
  to_air = 1,    // a radio puts the frame on the air at `time_ns`
  from_air = 2,  // the air delivers a frame the receiver decoded; it ended at `time_ns`
};

struct AirEnvelope {
  AirDirection direction = AirDirection::to_air;
  // The sending radio as the air numbers them: 0 the gateway, i loop i's node.
  std::uint16_t radio = 0;
  std::uint32_t sequence = 0;  // per sender, counting up from 0 (gaps: lost datagrams)
  DurationNs airtime_ns = 0;   // > 0, scenario ns
  // The processing delay the sender waited on purpose before the frame (the scenario's
  // processing_delay + jitter), ≥ 0; the air subtracts it from the slot-start error.
  DurationNs added_delay_ns = 0;
  // ≥ 0, scenario ns on the shared testbed clock: to the air, the frame's wanted start (the
  // air starts it then, or on arrival if the envelope comes later); from the air, its end.
  TimeNs time_ns = 0;
  mac::Frame frame;
};

// Throws std::invalid_argument for a non-positive airtime, a negative delay or time, or a frame
// that mac::encode refuses.
std::vector<std::uint8_t> encode(const AirEnvelope& envelope);

enum class AirDecodeError {
  truncated,  // shorter than the header or than its frame length asks for
  bad_magic,  // not "NCAR"
  bad_version,
  bad_direction,
  bad_airtime,     // airtime ≤ 0, added delay < 0 or time < 0
  trailing_bytes,  // longer than header + frame length
  bad_frame,       // the frame is not one valid wire-format frame (mac::decode)
};
inline constexpr std::size_t air_decode_error_count = 7;
const char* name(AirDecodeError error);

using AirDecodeResult = std::variant<AirEnvelope, AirDecodeError>;

// Never throws (std::bad_alloc ends the program), never reads outside `bytes`.
AirDecodeResult decode_air_envelope(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace ncsmac::testbed
