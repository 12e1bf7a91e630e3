// libFuzzer target for testbed::decode_air_envelope (docs/app-protocol.md, "Air envelope";
// run by scripts/fuzz-decode): the decoder of every datagram between the radios, the gateway
// and the virtual air, the wire-format frame inside included. It must never crash, throw or
// read outside its input (ASan, UBSan), and whatever it accepts must re-encode to exactly the
// input bytes.
//
// Each input is tried twice: as it is, and with the CRC of its inner frame (the envelope's
// last two bytes) made right, so that mutations get past the CRC into the frame's parsers.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <variant>
#include <vector>

#include "ncsmac/mac/crc16.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/testbed/air_envelope.hpp"

namespace {

void check_canonical(std::span<const std::uint8_t> bytes) {
  const ncsmac::testbed::AirDecodeResult result = ncsmac::testbed::decode_air_envelope(bytes);
  const auto* envelope = std::get_if<ncsmac::testbed::AirEnvelope>(&result);
  if (envelope == nullptr) return;
  const std::vector<std::uint8_t> encoded = ncsmac::testbed::encode(*envelope);
  if (encoded.size() != bytes.size() || !std::equal(encoded.begin(), encoded.end(), bytes.begin())) {
    std::fprintf(stderr, "air_envelope_fuzzer: a decoded envelope re-encodes to other bytes\n");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  check_canonical(input);
  constexpr std::size_t header = ncsmac::testbed::air_header_bytes;
  if (size >= header + ncsmac::mac::crc_size_bytes) {
    std::vector<std::uint8_t> fixed(input.begin(), input.end());
    const std::uint16_t crc = ncsmac::mac::crc16_kermit(
        input.subspan(header, size - header - ncsmac::mac::crc_size_bytes));
    fixed[size - 2] = static_cast<std::uint8_t>(crc & 0xFFU);
    fixed[size - 1] = static_cast<std::uint8_t>(crc >> 8);
    check_canonical(fixed);
  }
  return 0;
}
