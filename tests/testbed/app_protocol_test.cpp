// The application protocol's codec (docs/app-protocol.md): the byte layout against a message
// written out by hand, round trips, and every malformed datagram rejected with its reason.
#include "ncsmac/testbed/app_protocol.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "fuzz_seed.hpp"
#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::testbed {
namespace {

AppMessage sample_message() {
  AppMessage m;
  m.type = AppMessageType::sample;
  m.loop_id = 3;
  m.sequence = 7;
  m.step = 42;
  m.sent_ns = 420'000'123;
  m.values = {1.5, -2.0};
  return m;
}

AppDecodeError error_of(const std::vector<std::uint8_t>& bytes) {
  const AppDecodeResult result = decode_app_message(bytes);
  EXPECT_TRUE(std::holds_alternative<AppDecodeError>(result));
  return std::holds_alternative<AppDecodeError>(result) ? std::get<AppDecodeError>(result)
                                                        : AppDecodeError{};
}

TEST(AppProtocol, LayoutIsTheDocumentedOne) {
  const std::vector<std::uint8_t> bytes = encode(sample_message());
  // 1.5 = 0x3FF8000000000000, -2.0 = 0xC000000000000000, little-endian.
  const std::vector<std::uint8_t> expected = {
      'N',  'C',  'A',  'P',  1, 1, 3,    0,    7, 0, 0, 0,  // magic, version, type, loop, sequence
      42,   0,    0,    0,    0, 0, 0,    0,                 // step
      0x7B, 0xB1, 0x08, 0x19, 0, 0, 0,    0,                 // sent_ns = 420000123
      2,    0,                                               // count
      0,    0,    0,    0,    0, 0, 0xF8, 0x3F, 0, 0, 0, 0, 0, 0, 0x00, 0xC0};  // values
  EXPECT_EQ(bytes, expected);
}

TEST(AppProtocol, EveryTypeRoundTrips) {
  for (const AppMessageType type : {AppMessageType::sample, AppMessageType::truth,
                                    AppMessageType::update, AppMessageType::input}) {
    AppMessage m = sample_message();
    m.type = type;
    m.step = -5;  // steps may be negative in the format
    const AppDecodeResult back = decode_app_message(encode(m));
    ASSERT_TRUE(std::holds_alternative<AppMessage>(back)) << name(type);
    EXPECT_EQ(std::get<AppMessage>(back), m) << name(type);
  }
}

TEST(AppProtocol, MalformedDatagramsAreRejectedWithTheirReason) {
  const std::vector<std::uint8_t> good = encode(sample_message());
  EXPECT_EQ(error_of({}), AppDecodeError::truncated);
  EXPECT_EQ(error_of(std::vector<std::uint8_t>(good.begin(), good.begin() + 29)),
            AppDecodeError::truncated);
  EXPECT_EQ(error_of(std::vector<std::uint8_t>(good.begin(), good.end() - 1)),
            AppDecodeError::truncated);
  std::vector<std::uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_EQ(error_of(longer), AppDecodeError::trailing_bytes);
  std::vector<std::uint8_t> bad = good;
  bad[0] = 'X';
  EXPECT_EQ(error_of(bad), AppDecodeError::bad_magic);
  bad = good;
  bad[4] = 2;
  EXPECT_EQ(error_of(bad), AppDecodeError::bad_version);
  for (const std::uint8_t type : std::initializer_list<std::uint8_t>{0, 5, 255}) {
    bad = good;
    bad[5] = type;
    EXPECT_EQ(error_of(bad), AppDecodeError::bad_type);
  }
  bad = good;
  bad[6] = 0;
  bad[7] = 0;
  EXPECT_EQ(error_of(bad), AppDecodeError::bad_loop);
  bad[6] = 0xFF;
  bad[7] = 0xFF;
  EXPECT_EQ(error_of(bad), AppDecodeError::bad_loop);
  for (const std::uint8_t count : std::initializer_list<std::uint8_t>{0, 17}) {
    bad = good;
    bad[28] = count;
    EXPECT_EQ(error_of(bad), AppDecodeError::bad_count);
  }
}

// Random bytes and random corruptions of a good message never crash the decoder, and what it
// accepts encodes back to the same bytes (the format is canonical). Seeded: fixed inputs.
TEST(AppProtocol, RandomBytesNeverCrashAndAcceptedOnesAreCanonical) {
  RandomStream random(1, StreamPurpose::test, 14);
  const std::vector<std::uint8_t> good = encode(sample_message());
  std::size_t accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> bytes = good;
    if (trial % 2 == 0) {
      bytes.resize(random.below(80));
      for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(random.below(256));
    } else {
      bytes[random.below(bytes.size())] = static_cast<std::uint8_t>(random.below(256));
    }
    const AppDecodeResult result = decode_app_message(bytes);
    if (const auto* m = std::get_if<AppMessage>(&result)) {
      ++accepted;
      EXPECT_EQ(encode(*m), bytes);
    }
  }
  EXPECT_GT(accepted, 0u);  // corrupted values and steps are still messages
}

TEST(AppProtocol, EncodeRefusesWhatDecodeWouldReject) {
  AppMessage m = sample_message();
  m.loop_id = 0;
  EXPECT_THROW(encode(m), std::invalid_argument);
  m = sample_message();
  m.values.clear();
  EXPECT_THROW(encode(m), std::invalid_argument);
}

// One message of each type, the largest (16 entries) among them.
TEST(AppProtocolCorpus, SeedFilesAreMessagesOfEveryType) {
  for (const AppMessageType type : {AppMessageType::sample, AppMessageType::truth,
                                    AppMessageType::update, AppMessageType::input}) {
    AppMessage message = sample_message();
    message.type = type;
    if (type == AppMessageType::input) message.values = {-0.5};
    if (type == AppMessageType::truth) message.values.assign(16, 0.125);
    expect_fuzz_seed("corpus_app", name(type), encode(message));
  }
}

}  // namespace
}  // namespace ncsmac::testbed
