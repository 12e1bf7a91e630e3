// The MAC frames every protocol exchanges (paper, section "Design and Implementation",
// subsection "Synchronization": a MAC header with type, sequence number, source and
// destination; a protocol-specific payload; a CRC-16 trailer). Here a frame is plain data;
// its bytes on the air are defined by mac/wire_format.hpp and docs/wire-format.md.
//
// Four frame types cover the paper's three mechanisms (section "MAC Protocols"):
//   beacon  GW → all    slot timing for SA, ADRA, RR and MEF; the schedule for RR and MEF
//   poll    GW → node   WiFresh and pMEF ask one loop for its freshest status update
//   data    node → GW   a status update (ν, x[ν]) of one loop
//   ack     GW → node   confirms a data frame; ADRA's nodes estimate their AoI from ACKs
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include "ncsmac/core/bounded_vector.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac::mac {

// Control loops are numbered 1..N (paper: i ∈ {1, ..., N}); 0 means "no loop" where a field
// allows it (an unassigned slot of a schedule). In memory a loop id and an address are 32
// bits, so that the simulator, which never encodes a frame, runs networks of more than 2^16
// loops; the wire format carries 16 bits and refuses larger ids (mac/wire_format.hpp:
// wire_max_loop_id), and so do the testbed and the radios when they are configured.
using LoopId = std::uint32_t;
inline constexpr LoopId no_loop = 0;
inline constexpr LoopId max_loop_id = 0xFFFF'FFFE;  // the largest value stays the broadcast address

// A radio's MAC address: the gateway is 0, loop i's node is i, and broadcast_address reaches
// everyone (0xFFFF on the wire).
using NodeAddress = std::uint32_t;
inline constexpr NodeAddress gateway_address = 0;
inline constexpr NodeAddress broadcast_address = 0xFFFF'FFFF;
constexpr NodeAddress node_address(LoopId loop) {
  return loop;
}

enum class FrameType : std::uint8_t { beacon = 1, poll = 2, data = 3, ack = 4 };

// Limits every valid frame keeps (the wire format's decoder enforces them, the encoder
// requires them).
inline constexpr std::size_t max_frame_length_slots = 1024;  // beacon frame length and schedule
inline constexpr std::size_t min_state_entries = 1;          // data: state dimension n
inline constexpr std::size_t max_state_entries = 16;

// The two variable-length fields, inline up to the limits above: making, copying or
// destroying a frame never allocates, and a copy copies the used entries only.
using Schedule = BoundedVector<LoopId, max_frame_length_slots>;
using UpdateState = BoundedVector<double, max_state_entries>;

// The MAC header without its type field: on the air the header also carries the frame type,
// which is derived from the payload (Frame::type()) so that the two can never disagree.
struct MacHeader {
  std::uint16_t sequence = 0;  // per-sender counter, wraps at 2^16
  NodeAddress source = gateway_address;
  NodeAddress destination = broadcast_address;

  friend bool operator==(const MacHeader&, const MacHeader&) = default;
};

// Sent by the GW at the start of every frame of slots (paper: every 20 slots of 10 ms). A node
// takes the beacon's arrival as the start of slot `slot_index` and counts slots from there.
struct Beacon {
  static constexpr FrameType type = FrameType::beacon;

  std::uint16_t frame_length_slots = 0;  // slots per frame, 1..max_frame_length_slots
  std::uint32_t slot_duration_us = 0;    // length of one slot in microseconds, ≥ 1
  std::uint64_t slot_index = 0;  // absolute index of this frame's first slot since the start
  // One loop id per slot of this frame (RR, MEF), or empty for protocols without a schedule
  // (SA, ADRA); no_loop marks an unassigned slot.
  Schedule schedule;

  friend bool operator==(const Beacon&, const Beacon&) = default;
};

// The GW asks loop `loop_id` for its freshest status update (WiFresh, pMEF).
struct Poll {
  static constexpr FrameType type = FrameType::poll;

  LoopId loop_id = no_loop;  // 1..max_loop_id

  friend bool operator==(const Poll&, const Poll&) = default;
};

// A status update (ν, x[ν]) of one loop: the state sampled at step ν (paper: generation time
// of the freshest update, in sampling periods).
struct Data {
  static constexpr FrameType type = FrameType::data;

  LoopId loop_id = no_loop;           // 1..max_loop_id
  std::uint32_t update_sequence = 0;  // per-loop counter of updates handed to the radio
  Step generation_step = 0;           // ν, in sampling periods since the start (may be < 0)
  // x[ν], min_state_entries..max_state_entries entries; any bit pattern (NaN, ±inf) is carried
  // unchanged. Note that operator== compares values, so a NaN entry makes two frames unequal.
  UpdateState state;

  friend bool operator==(const Data&, const Data&) = default;
};

// The GW confirms that it received update `acked_update_sequence` of loop `loop_id`, generated
// at step `generation_step`; ADRA's nodes count their AoI from the last acknowledged ν.
struct Ack {
  static constexpr FrameType type = FrameType::ack;

  LoopId loop_id = no_loop;  // 1..max_loop_id
  std::uint32_t acked_update_sequence = 0;
  Step generation_step = 0;  // ν of the acknowledged update

  friend bool operator==(const Ack&, const Ack&) = default;
};

using Payload = std::variant<Beacon, Poll, Data, Ack>;

struct Frame {
  MacHeader header;
  Payload payload;

  FrameType type() const {
    return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::type; }, payload);
  }

  friend bool operator==(const Frame&, const Frame&) = default;
};

// "beacon", "poll", "data", "ack", or "unknown" for a value outside the enum.
const char* name(FrameType type);

// What makes `frame` break the limits above (a sentence naming the field), or nullopt when it
// keeps them all: the source is not the broadcast address; a beacon has 1..1024 slots, a slot
// duration ≥ 1 µs and a schedule that is empty or has one entry per slot, each no_loop or a
// loop id; a poll, data or ack names a loop id 1..max_loop_id; a data frame has 1..16 states.
std::optional<std::string> frame_problem(const Frame& frame);

}  // namespace ncsmac::mac
