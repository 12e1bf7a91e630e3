#include "ncsmac/mac/wire_format.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <ostream>
#include <string>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/crc16.hpp"

namespace ncsmac::mac {
namespace {

using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

// ---------------------------------------------------------------------------------------------
// Helpers that build bytes by hand, independently of the encoder under test.

// Appends little-endian fields to a byte string.
class RawBytes {
 public:
  RawBytes& u8(std::uint64_t value) { return put(value, 1); }
  RawBytes& u16(std::uint64_t value) { return put(value, 2); }
  RawBytes& u32(std::uint64_t value) { return put(value, 4); }
  RawBytes& u64(std::uint64_t value) { return put(value, 8); }
  RawBytes& f64(double value) { return put(std::bit_cast<std::uint64_t>(value), 8); }
  const Bytes& bytes() const { return bytes_; }

 private:
  RawBytes& put(std::uint64_t value, int size_bytes) {
    for (int i = 0; i < size_bytes; ++i) {
      bytes_.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
    }
    return *this;
  }
  Bytes bytes_;
};

// Recomputes the CRC trailer (the last two bytes) of `frame` over the bytes before it.
Bytes with_fixed_crc(Bytes frame) {
  const std::uint16_t crc = crc16_kermit(std::span(frame).first(frame.size() - 2));
  frame[frame.size() - 2] = static_cast<std::uint8_t>(crc & 0xFFU);
  frame[frame.size() - 1] = static_cast<std::uint8_t>(crc >> 8);
  return frame;
}

struct RawHeader {
  std::uint8_t version = 1;
  std::uint16_t sequence = 7;
  std::uint16_t source = 1;
  std::uint16_t destination = 0;
};

// A frame with the given type byte and payload, as the documented layout says, with a valid
// CRC; the header fields can be set to anything.
Bytes raw_frame(std::uint8_t type, const Bytes& payload, RawHeader header = {}) {
  RawBytes out;
  out.u8(header.version).u8(type).u16(header.sequence).u16(header.source).u16(header.destination);
  out.u16(payload.size());
  Bytes frame = out.bytes();
  frame.insert(frame.end(), payload.begin(), payload.end());
  frame.resize(frame.size() + 2);
  return with_fixed_crc(std::move(frame));
}

// "ok" or the name of the decode error, so that a failed expectation reads well.
std::string outcome(const DecodeResult& result) {
  return result.ok() ? "ok" : name(result.error().code);
}
std::string outcome(const Bytes& bytes) {
  return outcome(decode(bytes));
}

std::vector<std::uint64_t> state_bits(const Data& data) {
  std::vector<std::uint64_t> bits;
  for (const double x : data.state) {
    bits.push_back(std::bit_cast<std::uint64_t>(x));
  }
  return bits;
}

// Equal fields, state entries compared bit by bit (NaN == NaN here, 0.0 != -0.0).
void expect_identical(const Frame& actual, const Frame& expected) {
  EXPECT_EQ(actual.header.sequence, expected.header.sequence);
  EXPECT_EQ(actual.header.source, expected.header.source);
  EXPECT_EQ(actual.header.destination, expected.header.destination);
  ASSERT_EQ(actual.payload.index(), expected.payload.index());
  if (const auto* data = std::get_if<Data>(&actual.payload)) {
    const auto& expected_data = std::get<Data>(expected.payload);
    EXPECT_EQ(data->loop_id, expected_data.loop_id);
    EXPECT_EQ(data->update_sequence, expected_data.update_sequence);
    EXPECT_EQ(data->generation_step, expected_data.generation_step);
    EXPECT_EQ(state_bits(*data), state_bits(expected_data));
  } else {
    EXPECT_TRUE(actual.payload == expected.payload);
  }
}

// ---------------------------------------------------------------------------------------------
// Frames used throughout.

// The frames of the golden byte vectors below.
Frame golden_beacon() {
  return Frame{{0x1234, gateway_address, broadcast_address},
               Beacon{4, 10'000, 0x0102030405060708, {1, 2, no_loop, 3}}};
}
Frame golden_poll() {
  return Frame{{0xBEEF, gateway_address, node_address(3)}, Poll{3}};
}
Frame golden_data() {
  return Frame{{0x0001, node_address(2), gateway_address}, Data{2, 0x89ABCDEF, -2, {1.0, -0.5}}};
}
Frame golden_ack() {
  return Frame{{0x0203, gateway_address, node_address(2)}, Ack{2, 0x89ABCDEF, 0x100000000}};
}

// Written out by hand from docs/wire-format.md; the CRCs come from an independent bitwise
// CRC-16/KERMIT (Python, 8 lines). A layout change breaks these on purpose.
const Bytes golden_beacon_bytes = {
    0x01, 0x01,                                      // version 1, type beacon
    0x34, 0x12,                                      // sequence 0x1234
    0x00, 0x00,                                      // source: gateway
    0xFF, 0xFF,                                      // destination: broadcast
    0x18, 0x00,                                      // payload length 24
    0x04, 0x00,                                      // frame_length_slots 4
    0x10, 0x27, 0x00, 0x00,                          // slot_duration_us 10000
    0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // slot_index 0x0102030405060708
    0x04, 0x00,                                      // 4 schedule entries
    0x01, 0x00, 0x02, 0x00, 0x00, 0x00, 0x03, 0x00,  // loops 1, 2, unassigned, 3
    0x76, 0x22,                                      // CRC 0x2276
};
const Bytes golden_poll_bytes = {
    0x01, 0x02,  // version 1, type poll
    0xEF, 0xBE,  // sequence 0xBEEF
    0x00, 0x00,  // source: gateway
    0x03, 0x00,  // destination: node 3
    0x02, 0x00,  // payload length 2
    0x03, 0x00,  // loop_id 3
    0x5F, 0xD4,  // CRC 0xD45F
};
const Bytes golden_data_bytes = {
    0x01, 0x03,                                      // version 1, type data
    0x01, 0x00,                                      // sequence 1
    0x02, 0x00,                                      // source: node 2
    0x00, 0x00,                                      // destination: gateway
    0x1F, 0x00,                                      // payload length 31
    0x02, 0x00,                                      // loop_id 2
    0xEF, 0xCD, 0xAB, 0x89,                          // update_sequence 0x89ABCDEF
    0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // generation_step -2
    0x02,                                            // 2 state entries
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // 1.0
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // -0.5
    0xD0, 0x2B,                                      // CRC 0x2BD0
};
const Bytes golden_ack_bytes = {
    0x01, 0x04,                                      // version 1, type ack
    0x03, 0x02,                                      // sequence 0x0203
    0x00, 0x00,                                      // source: gateway
    0x02, 0x00,                                      // destination: node 2
    0x0E, 0x00,                                      // payload length 14
    0x02, 0x00,                                      // loop_id 2
    0xEF, 0xCD, 0xAB, 0x89,                          // acked_update_sequence 0x89ABCDEF
    0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,  // generation_step 2^32
    0xBC, 0xD2,                                      // CRC 0xD2BC
};

// Typical frames of the paper's scenario (docs/wire-format.md, "Typical frame sizes").
Frame scalar_data_frame() {
  return Frame{{17, node_address(1), gateway_address}, Data{1, 42, 1234, {0.25}}};
}
Frame pendulum_data_frame() {
  return Frame{{17, node_address(2), gateway_address}, Data{2, 42, 1234, {0.01, -0.2, 0.03, 0.4}}};
}
Frame twenty_slot_beacon() {
  Schedule schedule(20);
  for (std::size_t slot = 0; slot < schedule.size(); ++slot) {
    schedule[slot] = static_cast<LoopId>(slot % 15 + 1);
  }
  return Frame{{3, gateway_address, broadcast_address}, Beacon{20, 10'000, 60, schedule}};
}
Frame unscheduled_beacon() {
  return Frame{{3, gateway_address, broadcast_address}, Beacon{20, 10'000, 60, {}}};
}
Frame max_beacon() {
  Schedule schedule(max_frame_length_slots);
  for (std::size_t slot = 0; slot < schedule.size(); ++slot) {
    schedule[slot] = static_cast<LoopId>(slot % 2 == 0 ? wire_max_loop_id - slot : slot);
  }
  return Frame{{0xFFFF, gateway_address, broadcast_address},
               Beacon{static_cast<std::uint16_t>(max_frame_length_slots),
                      std::numeric_limits<std::uint32_t>::max(),
                      std::numeric_limits<std::uint64_t>::max(), schedule}};
}
// 16 states with every special bit pattern: quiet and signalling NaNs with payloads, ±inf,
// −0, the smallest subnormal, the extremes.
Frame special_values_data_frame() {
  const std::vector<std::uint64_t> bits = {
      0x7FF8000000000000, 0xFFF8000000000000, 0x7FF0000000000001, 0xFFF4DEADBEEF0001,
      0x7FF0000000000000, 0xFFF0000000000000, 0x8000000000000000, 0x0000000000000001,
      0x7FEFFFFFFFFFFFFF, 0xFFEFFFFFFFFFFFFF, 0x0010000000000000, 0x3FF0000000000000,
      0x0000000000000000, 0x7FFFFFFFFFFFFFFF, 0xFFFFFFFFFFFFFFFF, 0x400921FB54442D18};
  UpdateState state;
  for (const std::uint64_t b : bits) {
    state.push_back(std::bit_cast<double>(b));
  }
  return Frame{{0, wire_max_loop_id, gateway_address},
               Data{wire_max_loop_id, std::numeric_limits<std::uint32_t>::max(),
                    std::numeric_limits<Step>::min(), state}};
}

struct NamedFrame {
  std::string name;
  Frame frame;
};
void PrintTo(const NamedFrame& named, std::ostream* os) {
  *os << named.name;
}

std::vector<NamedFrame> frames_of_every_kind() {
  return {
      {"golden_beacon", golden_beacon()},
      {"golden_poll", golden_poll()},
      {"golden_data", golden_data()},
      {"golden_ack", golden_ack()},
      {"scalar_data", scalar_data_frame()},
      {"pendulum_data", pendulum_data_frame()},
      {"twenty_slot_beacon", twenty_slot_beacon()},
      {"unscheduled_beacon", unscheduled_beacon()},
      {"one_slot_beacon", Frame{{0, 0, broadcast_address}, Beacon{1, 1, 0, {}}}},
      {"max_beacon", max_beacon()},
      {"special_values_data", special_values_data_frame()},
      {"max_step_data", Frame{{1, 1, 0}, Data{1, 0, std::numeric_limits<Step>::max(), {-0.0}}}},
      {"max_loop_poll", Frame{{0xFFFF, 0, wire_max_loop_id}, Poll{wire_max_loop_id}}},
      {"min_step_ack", Frame{{0, 0, 1}, Ack{1, 0, std::numeric_limits<Step>::min()}}},
      {"max_step_ack",
       Frame{{0xFFFF, 0, broadcast_address},
             Ack{wire_max_loop_id, 0xFFFFFFFF, std::numeric_limits<Step>::max()}}},
      {"negative_step_ack", Frame{{5, 0, 4}, Ack{4, 9, -1}}},
  };
}

// ---------------------------------------------------------------------------------------------
// Round trips.

class WireFormatRoundTrip : public ::testing::TestWithParam<NamedFrame> {};

TEST_P(WireFormatRoundTrip, DecodesToTheSameFrameBitForBit) {
  const Frame& frame = GetParam().frame;
  const Bytes bytes = encode(frame);
  const DecodeResult result = decode(bytes);
  ASSERT_TRUE(result.ok()) << result.error().message;
  expect_identical(result.frame(), frame);
  EXPECT_EQ(encode(result.frame()), bytes);
}

TEST_P(WireFormatRoundTrip, EncodedSizeIsTheSizeOfTheEncoding) {
  const Frame& frame = GetParam().frame;
  EXPECT_EQ(encoded_size(frame), encode(frame).size());
  EXPECT_EQ(encoded_size_unchecked(frame), encode(frame).size());
}

INSTANTIATE_TEST_SUITE_P(EveryKind, WireFormatRoundTrip,
                         ::testing::ValuesIn(frames_of_every_kind()),
                         [](const ::testing::TestParamInfo<NamedFrame>& test) {
                           return test.param.name;
                         });

// ---------------------------------------------------------------------------------------------
// The documented layout.

TEST(WireFormatGolden, BeaconBytes) {
  EXPECT_EQ(encode(golden_beacon()), golden_beacon_bytes);
  ASSERT_EQ(outcome(golden_beacon_bytes), "ok");
  expect_identical(decode(golden_beacon_bytes).frame(), golden_beacon());
}

TEST(WireFormatGolden, PollBytes) {
  EXPECT_EQ(encode(golden_poll()), golden_poll_bytes);
  ASSERT_EQ(outcome(golden_poll_bytes), "ok");
  expect_identical(decode(golden_poll_bytes).frame(), golden_poll());
}

TEST(WireFormatGolden, DataBytes) {
  EXPECT_EQ(encode(golden_data()), golden_data_bytes);
  ASSERT_EQ(outcome(golden_data_bytes), "ok");
  expect_identical(decode(golden_data_bytes).frame(), golden_data());
}

TEST(WireFormatGolden, AckBytes) {
  EXPECT_EQ(encode(golden_ack()), golden_ack_bytes);
  ASSERT_EQ(outcome(golden_ack_bytes), "ok");
  expect_identical(decode(golden_ack_bytes).frame(), golden_ack());
}

// The sizes docs/wire-format.md lists.
TEST(WireFormatSizes, TypicalFrames) {
  EXPECT_EQ(frame_overhead_bytes, 12U);
  EXPECT_EQ(encoded_size(scalar_data_frame()), 35U);
  EXPECT_EQ(encoded_size(pendulum_data_frame()), 59U);
  EXPECT_EQ(encoded_size(twenty_slot_beacon()), 68U);
  EXPECT_EQ(encoded_size(unscheduled_beacon()), 28U);
  EXPECT_EQ(encoded_size(golden_poll()), 14U);
  EXPECT_EQ(encoded_size(golden_ack()), 26U);
  EXPECT_EQ(encoded_size(special_values_data_frame()), 155U);
  EXPECT_EQ(encoded_size(max_beacon()), 2076U);
}

// ---------------------------------------------------------------------------------------------
// Corrupted and malformed input.

std::vector<Bytes> valid_encodings() {
  std::vector<Bytes> encodings;
  for (const NamedFrame& named : frames_of_every_kind()) {
    encodings.push_back(encode(named.frame));
  }
  return encodings;
}

// The CRC-16 detects every single-bit error; a flip in the version or length field is caught
// before the CRC is checked.
TEST(WireFormatRejects, EverySingleBitFlip) {
  for (const Bytes& valid : valid_encodings()) {
    for (std::size_t byte = 0; byte < valid.size(); ++byte) {
      for (int bit = 0; bit < 8; ++bit) {
        Bytes flipped = valid;
        flipped[byte] = static_cast<std::uint8_t>(flipped[byte] ^ (1U << bit));
        const std::string got = outcome(flipped);
        SCOPED_TRACE("byte " + std::to_string(byte) + " bit " + std::to_string(bit));
        if (byte == 0) {
          EXPECT_EQ(got, "bad_version");
        } else if (byte == 8 || byte == 9) {
          EXPECT_TRUE(got == "truncated" || got == "trailing_bytes") << got;
        } else {
          EXPECT_EQ(got, "bad_crc");
        }
      }
    }
  }
}

TEST(WireFormatRejects, EveryTruncation) {
  for (const Bytes& valid : valid_encodings()) {
    for (std::size_t length = 0; length < valid.size(); ++length) {
      const Bytes prefix(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(length));
      EXPECT_EQ(outcome(prefix), "truncated") << "prefix of " << length << " bytes";
    }
  }
}

TEST(WireFormatRejects, TrailingBytes) {
  for (const Bytes& valid : valid_encodings()) {
    for (const int extra : {0x00, 0xFF}) {
      Bytes longer = valid;
      longer.push_back(static_cast<std::uint8_t>(extra));
      EXPECT_EQ(outcome(longer), "trailing_bytes");
    }
  }
  Bytes two_frames = golden_poll_bytes;
  two_frames.insert(two_frames.end(), golden_poll_bytes.begin(), golden_poll_bytes.end());
  const DecodeResult result = decode(two_frames);
  EXPECT_EQ(outcome(result), "trailing_bytes");
  EXPECT_THAT(result.error().message, HasSubstr("28 bytes, 14 more than the 14"));
}

// A payload one byte longer than its type's fields, with length and CRC consistent.
TEST(WireFormatRejects, PayloadLongerThanTheTypeNeeds) {
  for (const Bytes& valid : valid_encodings()) {
    Bytes payload(valid.begin() + 10, valid.end() - 2);
    payload.push_back(0);
    EXPECT_EQ(outcome(raw_frame(valid[1], payload)), "bad_length");
  }
}

TEST(WireFormatRejects, PayloadShorterThanTheTypeNeeds) {
  for (const Bytes& valid : valid_encodings()) {
    const Bytes payload(valid.begin() + 10, valid.end() - 3);
    EXPECT_EQ(outcome(raw_frame(valid[1], payload)), "bad_length");
  }
  for (const int type : {1, 2, 3, 4}) {
    EXPECT_EQ(outcome(raw_frame(static_cast<std::uint8_t>(type), {})), "bad_length");
  }
}

TEST(WireFormatRejects, CountsThatDisagreeWithThePayloadLength) {
  // A beacon announcing 3 schedule entries but carrying 2.
  RawBytes beacon;
  beacon.u16(3).u32(10'000).u64(0).u16(3).u16(1).u16(2);
  EXPECT_EQ(outcome(raw_frame(1, beacon.bytes())), "bad_length");
  // A data frame announcing 2 state entries but carrying 1.
  RawBytes data;
  data.u16(1).u32(0).u64(0).u8(2).f64(1.0);
  const DecodeResult result = decode(raw_frame(3, data.bytes()));
  EXPECT_EQ(outcome(result), "bad_length");
  EXPECT_THAT(result.error().message, HasSubstr("a state of 2 entries needs 31"));
}

TEST(WireFormatRejects, OtherVersions) {
  for (const int version : {0, 2, 0x81, 0xFF}) {
    Bytes other = golden_data_bytes;
    other[0] = static_cast<std::uint8_t>(version);
    EXPECT_EQ(outcome(other), "bad_version");
    EXPECT_EQ(outcome(with_fixed_crc(other)), "bad_version");
    // Only the version byte is read; a short frame of another version is still bad_version.
    EXPECT_EQ(outcome(Bytes{other[0]}), "bad_version");
  }
  Bytes v2 = golden_poll_bytes;
  v2[0] = 2;
  EXPECT_THAT(decode(v2).error().message, HasSubstr("format version 2"));
}

TEST(WireFormatRejects, UnknownTypes) {
  for (const int type : {0, 5, 6, 0x80, 0xFF}) {
    Bytes other = golden_ack_bytes;
    other[1] = static_cast<std::uint8_t>(type);
    EXPECT_EQ(outcome(with_fixed_crc(other)), "bad_type");
    EXPECT_EQ(outcome(other), "bad_crc");  // without a fixed CRC the corruption shows first
  }
}

TEST(WireFormatRejects, FieldsOutsideTheFrameLimits) {
  const auto beacon = [](std::uint64_t frame_length, std::uint64_t slot_us,
                         std::vector<std::uint16_t> schedule) {
    RawBytes out;
    out.u16(frame_length).u32(slot_us).u64(0).u16(schedule.size());
    for (const auto loop : schedule) {
      out.u16(loop);
    }
    return raw_frame(1, out.bytes(), {.source = 0, .destination = 0xFFFF});
  };
  EXPECT_EQ(outcome(beacon(20, 10'000, {})), "ok");
  EXPECT_EQ(outcome(beacon(0, 10'000, {})), "bad_field");
  EXPECT_EQ(outcome(beacon(1025, 10'000, {})), "bad_field");
  EXPECT_EQ(outcome(beacon(20, 0, {})), "bad_field");
  EXPECT_EQ(outcome(beacon(3, 10'000, {1, 2})), "bad_field");
  EXPECT_EQ(outcome(beacon(2, 10'000, {1, 0xFFFF})), "bad_field");
  // Schedule counts past the 1024 entries a beacon can hold, rejected before they are stored.
  EXPECT_EQ(outcome(beacon(1024, 10'000, std::vector<std::uint16_t>(1024, 1))), "ok");
  EXPECT_EQ(outcome(beacon(1024, 10'000, std::vector<std::uint16_t>(1025, 1))), "bad_field");
  EXPECT_EQ(outcome(beacon(1024, 10'000, std::vector<std::uint16_t>(30'000, 1))), "bad_field");
  EXPECT_THAT(decode(beacon(1024, 10'000, std::vector<std::uint16_t>(1025, 1))).error().message,
              HasSubstr("beacon.schedule has 1025 entries"));

  const auto data = [](std::uint16_t loop, std::size_t entries) {
    RawBytes out;
    out.u16(loop).u32(0).u64(0).u8(entries);
    for (std::size_t i = 0; i < entries; ++i) {
      out.f64(1.0);
    }
    return raw_frame(3, out.bytes());
  };
  EXPECT_EQ(outcome(data(1, 16)), "ok");
  EXPECT_EQ(outcome(data(1, 0)), "bad_field");
  EXPECT_EQ(outcome(data(1, 17)), "bad_field");
  EXPECT_EQ(outcome(data(1, 255)), "bad_field");
  EXPECT_EQ(outcome(data(0, 1)), "bad_field");
  EXPECT_EQ(outcome(data(0xFFFF, 1)), "bad_field");
  const DecodeResult too_large = decode(data(1, 17));
  EXPECT_THAT(too_large.error().message, HasSubstr("data.state has 17 entries, must be 1..16"));

  EXPECT_EQ(outcome(raw_frame(2, RawBytes().u16(0).bytes())), "bad_field");
  EXPECT_EQ(outcome(raw_frame(4, RawBytes().u16(0).u32(0).u64(0).bytes())), "bad_field");
  EXPECT_EQ(outcome(raw_frame(2, RawBytes().u16(1).bytes(), {.source = 0xFFFF})), "bad_field");
}

TEST(WireFormatRejects, WithReadableMessages) {
  EXPECT_THAT(decode(Bytes{}).error().message, HasSubstr("no bytes"));
  EXPECT_THAT(decode(Bytes{1, 3, 0}).error().message, HasSubstr("3 bytes, shorter than"));
  Bytes corrupted = golden_poll_bytes;
  corrupted[11] = 0x7F;
  EXPECT_THAT(decode(corrupted).error().message, HasSubstr("CRC-16 is 0xD45F"));
  Bytes unknown = golden_poll_bytes;
  unknown[1] = 9;
  EXPECT_THAT(decode(with_fixed_crc(unknown)).error().message, HasSubstr("frame type 9"));
}

TEST(WireFormatEncode, RefusesFramesOutsideTheLimits) {
  const Frame empty_state{{1, 1, 0}, Data{1, 0, 0, {}}};
  EXPECT_THROW(encode(empty_state), std::invalid_argument);
  EXPECT_THROW(encoded_size(empty_state), std::invalid_argument);
  const Frame huge_schedule{{1, 0, broadcast_address}, Beacon{20, 10'000, 0, Schedule(1024, 1)}};
  EXPECT_THROW(encode(huge_schedule), std::invalid_argument);
  EXPECT_THROW(encoded_size(huge_schedule), std::invalid_argument);
}

// Without the checks a refused frame gets the size its fields would take: 12 bytes of header
// and CRC around the payload's fixed part and entries.
TEST(WireFormatEncode, UncheckedSizeCountsTheFieldsOfARefusedFrame) {
  EXPECT_EQ(encoded_size_unchecked(Frame{{1, 1, 0}, Data{1, 0, 0, {}}}), 12U + 15U);
  EXPECT_EQ(encoded_size_unchecked(Frame{{1, 1, 0}, Data{100'000, 0, 0, {1.0, 2.0}}}),
            12U + 15U + 16U);
  EXPECT_EQ(encoded_size_unchecked(Frame{{0, 0, 100'000}, Poll{100'000}}), 12U + 2U);
  EXPECT_EQ(encoded_size_unchecked(Frame{{0, 0, 100'000}, Ack{100'000, 0, 0}}), 12U + 14U);
  EXPECT_EQ(encoded_size_unchecked(
                Frame{{1, 0, broadcast_address}, Beacon{20, 10'000, 0, Schedule(1024, 1)}}),
            12U + 16U + 2U * 1024U);
}

// In memory loop ids and addresses are 32 bits (the simulator's 10^5 loops); on the air 16.
// A frame past them is valid (frame_problem) but refused by the wire format, naming the field.
TEST(WireFormatEncode, RefusesLoopIdsAndAddressesPastSixteenBits) {
  const auto message = [](const Frame& frame) {
    EXPECT_EQ(frame_problem(frame), std::nullopt);
    try {
      encode(frame);
    } catch (const std::invalid_argument& e) {
      EXPECT_THROW(encoded_size(frame), std::invalid_argument);
      return std::string(e.what());
    }
    return std::string("encoded");
  };
  EXPECT_THAT(message(Frame{{0, 0, 100'000}, Poll{100'000}}),
              HasSubstr("header.destination is 100000"));
  EXPECT_THAT(message(Frame{{0, 0, 1}, Poll{0x1'0000}}),
              HasSubstr("poll.loop_id is 65536, the wire format carries loop ids up to 65534"));
  EXPECT_THAT(message(Frame{{0, 70'000, 0}, Data{1, 0, 0, {1.0}}}),
              HasSubstr("header.source is 70000"));
  EXPECT_THAT(message(Frame{{0, 1, 0}, Data{65'535, 0, 0, {1.0}}}),
              HasSubstr("data.loop_id is 65535"));
  EXPECT_THAT(message(Frame{{0, 0, 1}, Ack{123'456, 0, 0}}), HasSubstr("ack.loop_id is 123456"));
  EXPECT_THAT(message(Frame{{0, 0, broadcast_address}, Beacon{2, 10'000, 0, {1, 65'535}}}),
              HasSubstr("beacon.schedule[1] is 65535"));
  // The limits themselves go on the air, the broadcast address as 0xFFFF.
  EXPECT_EQ(message(Frame{{0, wire_max_loop_id, broadcast_address}, Poll{wire_max_loop_id}}),
            "encoded");
  const Bytes bytes = encode(Frame{{0, 0, broadcast_address}, Poll{1}});
  EXPECT_EQ(bytes[6], 0xFF);
  EXPECT_EQ(bytes[7], 0xFF);
  EXPECT_EQ(decode(bytes).frame().header.destination, broadcast_address);
}

// ---------------------------------------------------------------------------------------------
// Random input: never a crash, and whatever decodes re-encodes to the same bytes.

void expect_canonical(const Bytes& bytes, const DecodeResult& result) {
  if (result.ok()) {
    EXPECT_EQ(encode(result.frame()), bytes);
    EXPECT_EQ(encoded_size(result.frame()), bytes.size());
  }
}

TEST(WireFormatRandom, GarbageNeverCrashesAndWhatDecodesIsCanonical) {
  RandomStream rng(2026, StreamPurpose::test, 1);
  const auto random_bytes = [&rng](std::size_t count) {
    Bytes bytes(count);
    for (auto& byte : bytes) {
      byte = static_cast<std::uint8_t>(rng.bits());
    }
    return bytes;
  };
  std::map<std::string, int> outcomes;
  for (int trial = 0; trial < 100'000; ++trial) {
    Bytes bytes;
    switch (trial % 4) {
      case 0:  // anything
        bytes = random_bytes(rng.below(64));
        break;
      case 1:  // the right version, the rest anything
        bytes = random_bytes(1 + rng.below(64));
        bytes[0] = wire_format_version;
        break;
      case 2:  // a consistent header and (mostly) CRC around a random payload and type
        bytes = raw_frame(static_cast<std::uint8_t>(rng.below(6)), random_bytes(rng.below(48)),
                          {.sequence = static_cast<std::uint16_t>(rng.bits())});
        if (rng.bernoulli(0.1)) {
          bytes.back() = static_cast<std::uint8_t>(bytes.back() ^ 0x01U);
        }
        break;
      default: {  // as 2, with a payload length that fits a small count
        const auto type = static_cast<std::uint8_t>(1 + rng.below(4));
        const std::size_t entries = rng.below(20);
        const std::size_t payload_bytes = type == 1   ? 16 + 2 * entries
                                    : type == 3 ? 15 + 8 * entries
                                    : type == 2 ? 2
                                                : 14;
        Bytes payload = random_bytes(payload_bytes);
        if (type == 1) {  // frame length = entries, with a full or an empty schedule
          payload[0] = static_cast<std::uint8_t>(entries);
          payload[1] = 0;
          payload[14] = static_cast<std::uint8_t>(rng.below(2) == 0 ? entries : 0);
          payload[15] = 0;
          if (payload[14] == 0) {
            payload.resize(16);
          }
        } else if (type == 3) {
          payload[14] = static_cast<std::uint8_t>(entries);
        }
        bytes = raw_frame(type, payload, {.source = static_cast<std::uint16_t>(rng.bits())});
      }
    }
    const DecodeResult result = decode(bytes);
    ++outcomes[outcome(result)];
    expect_canonical(bytes, result);
  }
  // The generator reaches every check of the decoder.
  for (const char* expected : {"ok", "truncated", "trailing_bytes", "bad_version", "bad_crc",
                               "bad_type", "bad_length", "bad_field"}) {
    EXPECT_GT(outcomes[expected], 0) << expected;
  }
}

TEST(WireFormatRandom, MutatedFramesAreRejectedOrCanonical) {
  RandomStream rng(2026, StreamPurpose::test, 2);
  int decoded = 0;
  for (const Bytes& valid : valid_encodings()) {
    for (int trial = 0; trial < 2'000; ++trial) {
      Bytes mutated = valid;
      const std::uint64_t changes = 1 + rng.below(4);
      for (std::uint64_t i = 0; i < changes; ++i) {
        mutated[rng.below(mutated.size())] = static_cast<std::uint8_t>(rng.bits());
      }
      if (rng.bernoulli(0.5)) {
        mutated = with_fixed_crc(mutated);
      }
      const DecodeResult result = decode(mutated);
      decoded += result.ok() ? 1 : 0;
      expect_canonical(mutated, result);
    }
  }
  EXPECT_GT(decoded, 0);
}

// ---------------------------------------------------------------------------------------------
// The fuzzer's seed corpus, fuzz/corpus/<name>.bin: one valid frame of each kind. Run this
// test with NCSMAC_WRITE_FUZZ_CORPUS=1 to rewrite the files after a format change.

std::string corpus_path(const std::string& name) {
  return std::string(NCSMAC_SOURCE_DIR) + "/fuzz/corpus/" + name + ".bin";
}

TEST(WireFormatCorpus, SeedFilesAreTheEncodingsOfFramesOfEveryKind) {
  const bool write = std::getenv("NCSMAC_WRITE_FUZZ_CORPUS") != nullptr;
  for (const NamedFrame& named : frames_of_every_kind()) {
    const Bytes expected = encode(named.frame);
    if (write) {
      std::ofstream out(corpus_path(named.name), std::ios::binary);
      out.write(reinterpret_cast<const char*>(expected.data()),  // NOLINT: byte I/O
                static_cast<std::streamsize>(expected.size()));
      ASSERT_TRUE(out.good()) << corpus_path(named.name);
      continue;
    }
    std::ifstream in(corpus_path(named.name), std::ios::binary);
    ASSERT_TRUE(in.good()) << corpus_path(named.name)
                           << " is missing; rerun with NCSMAC_WRITE_FUZZ_CORPUS=1";
    const Bytes stored{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_EQ(stored, expected) << corpus_path(named.name)
                                << " is stale; rerun with NCSMAC_WRITE_FUZZ_CORPUS=1";
  }
}

}  // namespace
}  // namespace ncsmac::mac
