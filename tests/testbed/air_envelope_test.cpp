// The air envelope (docs/app-protocol.md, "Air envelope"): round trips with a wire-format
// frame inside, and malformed envelopes rejected with their reason.
#include "ncsmac/testbed/air_envelope.hpp"

#include <gtest/gtest.h>

#include "fuzz_seed.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::testbed {
namespace {

AirEnvelope data_envelope() {
  mac::Data data;
  data.loop_id = 2;
  data.update_sequence = 9;
  data.generation_step = 77;
  data.state = {0.25};
  AirEnvelope e;
  e.direction = AirDirection::to_air;
  e.radio = 2;
  e.sequence = 5;
  e.airtime_ns = 3'000'000;
  e.added_delay_ns = 812'345;
  e.time_ns = 1'234'567'890;
  e.frame = mac::Frame{mac::MacHeader{11, mac::node_address(2), mac::gateway_address}, data};
  return e;
}

AirDecodeError error_of(const std::vector<std::uint8_t>& bytes) {
  const AirDecodeResult result = decode_air_envelope(bytes);
  EXPECT_TRUE(std::holds_alternative<AirDecodeError>(result));
  return std::holds_alternative<AirDecodeError>(result) ? std::get<AirDecodeError>(result)
                                                        : AirDecodeError{};
}

TEST(AirEnvelope, HeaderThenTheWireFormatFrameUnchanged) {
  const AirEnvelope e = data_envelope();
  const std::vector<std::uint8_t> bytes = encode(e);
  const std::vector<std::uint8_t> frame = mac::encode(e.frame);
  ASSERT_EQ(bytes.size(), air_header_bytes + frame.size());
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin() + air_header_bytes, bytes.end()), frame);
  EXPECT_EQ(bytes[36] | (bytes[37] << 8), static_cast<int>(frame.size()));
  const AirDecodeResult back = decode_air_envelope(bytes);
  ASSERT_TRUE(std::holds_alternative<AirEnvelope>(back));
  const AirEnvelope& d = std::get<AirEnvelope>(back);
  EXPECT_EQ(d.direction, e.direction);
  EXPECT_EQ(d.radio, e.radio);
  EXPECT_EQ(d.sequence, e.sequence);
  EXPECT_EQ(d.airtime_ns, e.airtime_ns);
  EXPECT_EQ(d.added_delay_ns, e.added_delay_ns);
  EXPECT_EQ(d.time_ns, e.time_ns);
  EXPECT_EQ(d.frame, e.frame);
}

TEST(AirEnvelope, MalformedEnvelopesAreRejectedWithTheirReason) {
  const std::vector<std::uint8_t> good = encode(data_envelope());
  EXPECT_EQ(error_of({}), AirDecodeError::truncated);
  EXPECT_EQ(error_of(std::vector<std::uint8_t>(good.begin(), good.end() - 1)),
            AirDecodeError::truncated);
  std::vector<std::uint8_t> bad = good;
  bad.push_back(0);
  EXPECT_EQ(error_of(bad), AirDecodeError::trailing_bytes);
  bad = good;
  bad[3] = 'P';  // an app-protocol datagram is not an envelope
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_magic);
  bad = good;
  bad[4] = 0;
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_version);
  bad = good;
  bad[5] = 3;
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_direction);
  bad = good;
  for (std::size_t k = 12; k < 20; ++k) bad[k] = 0;  // airtime 0
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_airtime);
  bad = good;
  bad[27] = 0x80;  // added delay < 0
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_airtime);
  bad = good;
  bad[35] = 0x80;  // time < 0
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_airtime);
  bad = good;
  bad.back() ^= 1;  // the frame's CRC
  EXPECT_EQ(error_of(bad), AirDecodeError::bad_frame);
}

// Corruptions never crash the decoder; seeded, so the inputs are fixed.
TEST(AirEnvelope, RandomCorruptionsNeverCrash) {
  RandomStream random(1, StreamPurpose::test, 15);
  const std::vector<std::uint8_t> good = encode(data_envelope());
  std::size_t rejected = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> bytes = good;
    bytes.resize(random.below(good.size() + 8));
    for (std::size_t k = 0; k < 3; ++k) {
      if (!bytes.empty())
        bytes[random.below(bytes.size())] = static_cast<std::uint8_t>(random.below(256));
    }
    rejected += std::holds_alternative<AirDecodeError>(decode_air_envelope(bytes)) ? 1 : 0;
  }
  EXPECT_GT(rejected, 19000u);  // nearly every cut or corrupted envelope
}

// A data frame to the air, and a beacon (with a schedule), a poll and an ack from it.
TEST(AirEnvelopeCorpus, SeedFilesAreEnvelopesOfEveryFrameKind) {
  expect_fuzz_seed("corpus_air", "to_air_data", encode(data_envelope()));
  AirEnvelope from = data_envelope();
  from.direction = AirDirection::from_air;
  from.radio = 1;
  from.added_delay_ns = 0;
  mac::Beacon beacon;
  beacon.frame_length_slots = 4;
  beacon.slot_duration_us = 10'000;
  beacon.slot_index = 80;
  beacon.schedule = {1, 2, 0, 1};
  from.frame = mac::Frame{mac::MacHeader{3, mac::gateway_address, mac::broadcast_address}, beacon};
  expect_fuzz_seed("corpus_air", "from_air_beacon", encode(from));
  mac::Poll poll;
  poll.loop_id = 1;
  from.frame = mac::Frame{mac::MacHeader{4, mac::gateway_address, 1}, poll};
  expect_fuzz_seed("corpus_air", "from_air_poll", encode(from));
  mac::Ack ack;
  ack.loop_id = 1;
  ack.acked_update_sequence = 9;
  ack.generation_step = 77;
  from.frame = mac::Frame{mac::MacHeader{5, mac::gateway_address, 1}, ack};
  expect_fuzz_seed("corpus_air", "from_air_ack", encode(from));
}

}  // namespace
}  // namespace ncsmac::testbed
