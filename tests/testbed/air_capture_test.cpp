// The air's capture packet against docs/testbed.md's table, byte by byte.
#include "ncsmac/testbed/air_capture.hpp"

#include <gtest/gtest.h>

#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::testbed {
namespace {

TEST(AirCapture, HeaderThenTheWireFormatFrame) {
  mac::Poll poll;
  poll.loop_id = 3;
  AirFrameRecord record;
  record.start = 5;
  record.airtime = 0x0102030405060708;
  record.sender = 0x0A0B;
  record.outcome = AirOutcome::collided;
  record.receivers = {2, 0x0304};
  record.frame = mac::Frame{mac::MacHeader{0xBEEF, mac::gateway_address, 3}, poll};
  const std::vector<std::uint8_t> packet = encode_capture(record);
  const std::vector<std::uint8_t> header{1,    3,    0x0B, 0x0A, 0x08, 0x07, 0x06, 0x05, 0x04,
                                         0x03, 0x02, 0x01, 2,    0,    2,    0,    0x04, 0x03};
  ASSERT_EQ(packet.size(), header.size() + 14);  // a poll is 14 bytes (docs/wire-format.md)
  EXPECT_EQ(std::vector<std::uint8_t>(packet.begin(), packet.begin() + 18), header);
  EXPECT_EQ(std::vector<std::uint8_t>(packet.begin() + 18, packet.end()), mac::encode(record.frame));
}

TEST(AirCapture, NoReceivers) {
  mac::Data data;
  data.loop_id = 1;
  data.state = {0.5};
  AirFrameRecord record;
  record.airtime = 1;
  record.sender = 1;
  record.outcome = AirOutcome::link_loss;
  record.frame = mac::Frame{mac::MacHeader{0, 1, mac::gateway_address}, data};
  const std::vector<std::uint8_t> packet = encode_capture(record);
  ASSERT_EQ(packet.size(), air_capture_header_bytes + 35);  // a scalar data frame: 35 bytes
  EXPECT_EQ(packet[1], 4);
  EXPECT_EQ(packet[12], 0);
  EXPECT_EQ(packet[13], 0);
}

}  // namespace
}  // namespace ncsmac::testbed
