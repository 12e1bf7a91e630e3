// PDUs as the MAC blocks exchange them: pmt::cons(metadata dictionary, u8 vector). The
// conversions between a PDU and bytes, and the stats dictionary from stats_fields.
#pragma once

#include <pmt/pmt.h>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "stats_fields.hpp"

namespace ncsmac::radio {

// The bytes of `message` if it is a PDU whose data is a u8 vector (the metadata may be any
// dictionary or nil), else nullopt. The span points into `message`.
std::optional<std::span<const std::uint8_t>> pdu_bytes(const pmt::pmt_t& message);

// A PDU with metadata {key: value} and a copy of `bytes`.
pmt::pmt_t make_pdu(const pmt::pmt_t& key, const pmt::pmt_t& value,
                    const std::vector<std::uint8_t>& bytes);

pmt::pmt_t stats_dict(const std::vector<StatsField>& fields);

}  // namespace ncsmac::radio
