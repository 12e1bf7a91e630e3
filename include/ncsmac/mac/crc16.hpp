// The frame check sequence of the wire format (paper, subsection "Synchronization": a 16-bit
// CRC detects errors, mainly from collisions). CRC-16/KERMIT, the CRC of IEEE 802.15.4's FCS
// and of the first author's GNU Radio MAC: polynomial 0x1021 reflected (0x8408), init 0,
// input and output reflected, final xor 0; check value 0x2189 for the ASCII "123456789".
#pragma once

#include <cstdint>
#include <span>

namespace ncsmac::mac {

std::uint16_t crc16_kermit(std::span<const std::uint8_t> bytes);

}  // namespace ncsmac::mac
