// The versioned binary wire format of mac::Frame, version 1 (docs/wire-format.md has the
// byte tables). Little-endian; a 10-byte header (version, type, sequence, source,
// destination, payload length), the payload, and a CRC-16/KERMIT trailer over all bytes before
// it (paper, subsection "Synchronization"). States are IEEE-754 binary64: exact, at 4 bytes
// per entry more than the float32 of the first author's GNU Radio MAC.
//
// The format is canonical: decode() accepts a byte string only if encode() of the decoded
// frame gives back exactly those bytes (no padding, no reserved bits; an entry count must
// agree with the payload length), so a frame has one encoding and a fuzzer can check that.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ncsmac/mac/decode_result.hpp"
#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

inline constexpr std::uint8_t wire_format_version = 1;
inline constexpr std::size_t header_size_bytes = 10;  // version .. payload length
inline constexpr std::size_t crc_size_bytes = 2;
inline constexpr std::size_t frame_overhead_bytes = header_size_bytes + crc_size_bytes;

// Loop ids and addresses are 16-bit fields on the air: loops 1..wire_max_loop_id, addresses
// 0..wire_max_loop_id, and wire_broadcast_address for mac::broadcast_address. A network of
// more loops runs in the simulator only; the testbed and the radios refuse it when configured.
inline constexpr LoopId wire_max_loop_id = 0xFFFE;
inline constexpr std::uint16_t wire_broadcast_address = 0xFFFF;

// What keeps a frame that passes frame_problem() off the air (a sentence naming the field:
// a loop id, schedule entry or address past wire_max_loop_id), or nullopt.
std::optional<std::string> wire_problem(const Frame& frame);

// The bytes of `frame`. Throws std::invalid_argument if frame_problem(frame) or
// wire_problem(frame) finds a problem.
std::vector<std::uint8_t> encode(const Frame& frame);

// encode(frame).size() without building the bytes, e.g. for a frame's airtime. Throws like
// encode().
std::size_t encoded_size(const Frame& frame);

// The same size without the checks: encoded_size(frame) for a frame that encode() accepts, and
// the size its fields would take for one it refuses. For the simulator, which never encodes a
// frame and needs only its airtime (its networks may also exceed the wire's 16-bit loop ids).
std::size_t encoded_size_unchecked(const Frame& frame);

// The frame in `bytes`, which must be exactly one encoded frame, or the first reason it is
// not (see DecodeErrorCode). Never throws (std::bad_alloc ends the program), never reads
// outside `bytes`; fuzzed by fuzz/decode_fuzzer.cpp.
DecodeResult decode(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace ncsmac::mac
