// libFuzzer target for testbed::decode_app_message (docs/app-protocol.md, run by
// scripts/fuzz-decode): the decoder of every datagram a plant, a controller and a radio's
// application side take. It must never crash, throw or read outside its input (ASan, UBSan),
// and whatever it accepts must re-encode to exactly the input bytes (decoding is strict: one
// message, every field carried, no trailing bytes).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <variant>
#include <vector>

#include "ncsmac/testbed/app_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  const ncsmac::testbed::AppDecodeResult result = ncsmac::testbed::decode_app_message(input);
  const auto* message = std::get_if<ncsmac::testbed::AppMessage>(&result);
  if (message == nullptr) return 0;
  const std::vector<std::uint8_t> encoded = ncsmac::testbed::encode(*message);
  if (encoded.size() != size || !std::equal(encoded.begin(), encoded.end(), input.begin())) {
    std::fprintf(stderr, "app_protocol_fuzzer: a decoded message re-encodes to other bytes\n");
    std::abort();
  }
  return 0;
}
