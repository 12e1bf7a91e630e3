// The air envelope, version 1 (docs/app-protocol.md, "Air envelope"): how a radio or the
// gateway hands a frame to the virtual air, and how the air hands a decoded frame to a
// receiver. The frame inside is the project's wire format (mac/wire_format.hpp), unchanged,
// so the GNU Radio stack can take the air's place behind the same sockets.
//
// Little-endian; a 30-byte header (magic "NCAR", version, direction, radio, sequence, airtime,
// added delay, frame length) and the frame's bytes.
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

inline constexpr std::uint8_t air_envelope_version = 1;
inline constexpr std::size_t air_header_bytes = 30;

enum class AirDirection : std::uint8_t {
  to_air = 1,    // a radio puts the frame on the air now
  from_air = 2,  // the air delivers a frame the receiver decoded, at the frame's end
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
  mac::Frame frame;
};

// Throws std::invalid_argument for a non-positive airtime, a negative delay or a frame that
// mac::encode refuses.
std::vector<std::uint8_t> encode(const AirEnvelope& envelope);

enum class AirDecodeError {
  truncated,  // shorter than the header or than its frame length asks for
  bad_magic,  // not "NCAR"
  bad_version,
  bad_direction,
  bad_airtime,     // airtime ≤ 0 or added delay < 0
  trailing_bytes,  // longer than header + frame length
  bad_frame,       // the frame is not one valid wire-format frame (mac::decode)
};
inline constexpr std::size_t air_decode_error_count = 7;
const char* name(AirDecodeError error);

using AirDecodeResult = std::variant<AirEnvelope, AirDecodeError>;

// Never throws (std::bad_alloc ends the program), never reads outside `bytes`.
AirDecodeResult decode_air_envelope(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace ncsmac::testbed
