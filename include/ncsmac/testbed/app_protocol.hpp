// The testbed's application protocol, version 1 (docs/app-protocol.md has the byte table):
// one UDP datagram per message between a loop's plant, its radio, the gateway and its
// controller. Any program that speaks it can take a plant's or a controller's place.
//
//   sample  plant → radio        x[t] with its step t: the status update the MAC sends
//   truth   plant → controller   x[t] again, for the KPIs only (‖x − x̂‖², LQG cost): the lab
//                                measures the true state; the controller never controls on it
//   update  gateway → controller the update (ν, x[ν]) the gateway's MAC delivered
//   input   controller → plant   u[t] for step t (the ideal wired actuation link)
//
// Little-endian; a 30-byte header (magic "NCAP", version, type, loop id, sequence, step,
// sent time, entry count) and `count` IEEE-754 binary64 entries. Decoding is strict: a
// datagram is accepted only if it is exactly one message of this version.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "ncsmac/core/bounded_vector.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::testbed {

inline constexpr std::uint8_t app_protocol_version = 1;
inline constexpr std::size_t app_header_bytes = 30;
inline constexpr std::size_t app_max_entries = mac::max_state_entries;

enum class AppMessageType : std::uint8_t { sample = 1, truth = 2, update = 3, input = 4 };

const char* name(AppMessageType type);

struct AppMessage {
  AppMessageType type = AppMessageType::sample;
  mac::LoopId loop_id = 1;  // 1..mac::wire_max_loop_id
  // Per sender and message type, counting up from 0: a receiver counts the gaps as lost.
  std::uint32_t sequence = 0;
  Step step = 0;       // t (sample, truth, input) or ν (update)
  TimeNs sent_ns = 0;  // the sender's scenario clock when it sent the message
  BoundedVector<double, app_max_entries> values;  // x (n entries) or u (m entries), 1..16

  friend bool operator==(const AppMessage&, const AppMessage&) = default;
};

// Throws std::invalid_argument for a loop id outside 1..mac::wire_max_loop_id or 0 values.
std::vector<std::uint8_t> encode(const AppMessage& message);

enum class AppDecodeError {
  truncated,       // shorter than the header, or than its entry count asks for
  bad_magic,       // not "NCAP"
  bad_version,     // another version of the protocol
  bad_type,        // no AppMessageType
  bad_loop,        // loop id 0 or the broadcast address
  bad_count,       // entry count 0 or above 16
  trailing_bytes,  // longer than the header and its entries
};
inline constexpr std::size_t app_decode_error_count = 7;
const char* name(AppDecodeError error);

using AppDecodeResult = std::variant<AppMessage, AppDecodeError>;

// The message in `bytes`, or the first reason it is none (checked in the order above, after
// the length of the header). Never throws, never reads outside `bytes`.
AppDecodeResult decode_app_message(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace ncsmac::testbed
