// What a MAC block counted at its ports, beside the machine's own mac::MacStats: datagrams and
// frames taken and refused. A refused input changes nothing in the machine; the block counts it
// and goes on (issue 15: malformed PDUs never crash a block).
#pragma once

#include <array>
#include <cstdint>

#include "ncsmac/mac/decode_result.hpp"

namespace ncsmac::radio {

inline constexpr std::size_t kDecodeErrorCodes = 7;  // mac::DecodeErrorCode's values

struct RadioCounters {
  std::uint64_t app_received = 0;         // application datagrams taken (node: samples of its loop)
  std::uint64_t app_rejected = 0;         // not one app message of this version, type and loop
  std::uint64_t app_sent = 0;             // gateway: updates forwarded to the controllers
  std::uint64_t phy_received = 0;         // wire-format frames decoded and handed to the machine
  std::uint64_t phy_rejected = 0;         // PDUs from the PHY that are no frame (any reason below)
  std::uint64_t phy_sent = 0;             // frames handed to the PHY
  std::uint64_t inputs_before_start = 0;  // inputs before scenario time 0, dropped
  // Messages on an input port that are no PDU, a pair (metadata, u8 vector); GNU Radio blocks
  // only: a driver sees bytes.
  std::uint64_t not_pdus = 0;
  // phy_rejected by the first reason mac::decode gave, indexed by mac::DecodeErrorCode.
  std::array<std::uint64_t, kDecodeErrorCodes> phy_rejected_by_reason{};

  void count_phy_rejected(mac::DecodeErrorCode code) {
    ++phy_rejected;
    ++phy_rejected_by_reason.at(static_cast<std::size_t>(code));
  }
};

}  // namespace ncsmac::radio
