#include "ncsmac/mac/crc16.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string_view>
#include <vector>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::mac {
namespace {

std::vector<std::uint8_t> bytes_of(std::string_view text) {
  return {text.begin(), text.end()};
}

// Bit-at-a-time CRC-16/KERMIT straight from its definition (reflected polynomial 0x8408), an
// implementation independent of Boost.CRC.
std::uint16_t reference_kermit(const std::vector<std::uint8_t>& bytes) {
  std::uint16_t crc = 0;
  for (const std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ byte);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1U) != 0 ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408U)
                            : static_cast<std::uint16_t>(crc >> 1);
    }
  }
  return crc;
}

TEST(Crc16Kermit, GivesTheStandardCheckValue) {
  EXPECT_EQ(crc16_kermit(bytes_of("123456789")), 0x2189);
}

TEST(Crc16Kermit, IsZeroForNoBytes) {
  EXPECT_EQ(crc16_kermit({}), 0);
}

TEST(Crc16Kermit, MatchesABitwiseReferenceOnRandomData) {
  RandomStream rng(1, StreamPurpose::test, 16);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> data(rng.below(300));
    for (auto& byte : data) {
      byte = static_cast<std::uint8_t>(rng.bits());
    }
    EXPECT_EQ(crc16_kermit(data), reference_kermit(data)) << "length " << data.size();
  }
}

// With the CRC appended little-endian, the CRC over data + CRC is 0 (the residue of a
// reflected CRC with final xor 0), a property receivers can use.
TEST(Crc16Kermit, DataFollowedByItsCrcHasResidueZero) {
  std::vector<std::uint8_t> data = bytes_of("status update");
  const std::uint16_t crc = crc16_kermit(data);
  data.push_back(static_cast<std::uint8_t>(crc & 0xFFU));
  data.push_back(static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(crc16_kermit(data), 0);
}

}  // namespace
}  // namespace ncsmac::mac
