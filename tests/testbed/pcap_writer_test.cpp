// The pcap file against the libpcap format (nanosecond variant): global header fields and each
// record header, byte by byte.
#include "ncsmac/testbed/pcap_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

namespace ncsmac::testbed {
namespace {

std::vector<std::uint8_t> read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::filesystem::path temp_file(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string(name) + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
          ".pcap");
}

TEST(PcapWriter, GlobalHeaderThenOneRecordPerPacket) {
  const std::filesystem::path path = temp_file("pcap_writer_test");
  {
    PcapWriter writer(path.string(), pcap_linktype_user0);
    writer.write(3 * kSecond + 250, std::vector<std::uint8_t>{0xAA, 0xBB, 0xCC});
    writer.write(0, std::vector<std::uint8_t>{});
    EXPECT_EQ(writer.records(), 2u);
  }
  const std::vector<std::uint8_t> bytes = read_all(path);
  std::filesystem::remove(path);
  const std::vector<std::uint8_t> expected{
      0x4D, 0x3C, 0xB2, 0xA1,  // magic 0xa1b23c4d: nanosecond timestamps
      2,    0,    4,    0,     // version 2.4
      0,    0,    0,    0,    0, 0, 0, 0,  // thiszone, sigfigs
      0,    0,    4,    0,     // snaplen 262144
      147,  0,    0,    0,     // LINKTYPE_USER0
      3,    0,    0,    0,    250, 0, 0, 0, 3, 0, 0, 0, 3, 0, 0, 0, 0xAA, 0xBB, 0xCC,
      0,    0,    0,    0,    0,   0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(bytes, expected);
}

TEST(PcapWriter, AnUnwritablePathIsNamed) {
  try {
    PcapWriter writer("/nonexistent-dir/x.pcap", pcap_linktype_user0);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent-dir/x.pcap"), std::string::npos);
  }
}

TEST(PcapWriter, NegativeTimesAndOversizedPacketsAreRefused) {
  const std::filesystem::path path = temp_file("pcap_writer_refuse");
  PcapWriter writer(path.string(), pcap_linktype_user0);
  EXPECT_THROW(writer.write(-1, std::vector<std::uint8_t>{1}), std::invalid_argument);
  EXPECT_THROW(writer.write(0, std::vector<std::uint8_t>(pcap_snaplen_bytes + 1)),
               std::invalid_argument);
  EXPECT_EQ(writer.records(), 0u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ncsmac::testbed
