// libFuzzer target for mac::decode (docs/wire-format.md, run by scripts/fuzz-decode).
// decode() must never crash, throw or read outside its input (ASan, UBSan), and whatever it
// accepts must re-encode to exactly the input bytes: the format is canonical.
//
// Each input is tried twice: as it is, and with its last two bytes replaced by the right
// CRC-16, so that mutations get past the CRC check into the payload parsers.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "ncsmac/mac/crc16.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace {

using ncsmac::mac::crc_size_bytes;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "decode_fuzzer: %s\n", what);
  std::abort();
}

void check_canonical(std::span<const std::uint8_t> bytes) {
  const ncsmac::mac::DecodeResult result = ncsmac::mac::decode(bytes);
  if (!result.ok()) {
    if (result.error().message.empty()) {
      fail("a decode error without a message");
    }
    return;
  }
  const std::vector<std::uint8_t> encoded = ncsmac::mac::encode(result.frame());
  if (encoded.size() != bytes.size() ||
      !std::equal(encoded.begin(), encoded.end(), bytes.begin())) {
    fail("a decoded frame re-encodes to other bytes");
  }
  if (ncsmac::mac::encoded_size(result.frame()) != bytes.size()) {
    fail("encoded_size() differs from the size of the encoding");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  check_canonical(input);
  if (size >= crc_size_bytes) {
    std::vector<std::uint8_t> fixed(input.begin(), input.end());
    const std::uint16_t crc = ncsmac::mac::crc16_kermit(input.first(size - crc_size_bytes));
    fixed[size - 2] = static_cast<std::uint8_t>(crc & 0xFFU);
    fixed[size - 1] = static_cast<std::uint8_t>(crc >> 8);
    check_canonical(fixed);
  }
  return 0;
}
