// Frames and updates for the random-access tests: a plant's status update, the GW's beacon and
// ACK, and the data frames the actions carry.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <variant>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/mac_actions.hpp"

namespace ncsmac::mac::testing {

inline constexpr DurationNs slot_ns = 10 * kMillisecond;  // the paper's slot = T_s

// Update number `sequence` of loop `loop`, sampled at step `step`.
inline Data update(LoopId loop, Step step, std::uint32_t sequence) {
  Data d;
  d.loop_id = loop;
  d.update_sequence = sequence;
  d.generation_step = step;
  d.state = {static_cast<double>(step), -1.5};
  return d;
}

// The GW's beacon of the frame starting at slot `slot_index` (20 slots of 10 ms, no schedule).
inline Frame beacon_frame(std::uint64_t slot_index, NodeAddress source = gateway_address,
                          NodeAddress destination = broadcast_address) {
  Beacon b;
  b.frame_length_slots = 20;
  b.slot_duration_us = 10'000;
  b.slot_index = slot_index;
  return Frame{MacHeader{0, source, destination}, b};
}

// The GW's ACK of loop `loop`'s update generated at `step`.
inline Frame ack_frame(LoopId loop, Step step, std::uint32_t update_sequence,
                       NodeAddress destination, NodeAddress source = gateway_address) {
  return Frame{MacHeader{0, source, destination}, Ack{loop, update_sequence, step}};
}

// The data payloads of `actions.transmit`, failing the test on any other frame type.
inline std::vector<Data> sent_data(const MacActions& actions) {
  std::vector<Data> data;
  for (const Frame& frame : actions.transmit) {
    const auto* d = std::get_if<Data>(&frame.payload);
    EXPECT_NE(d, nullptr) << "a node sent a " << name(frame.type()) << " frame";
    if (d != nullptr) data.push_back(*d);
  }
  return data;
}

}  // namespace ncsmac::mac::testing
