#include "ncsmac/testbed/air_envelope.hpp"

#include <stdexcept>

#include "byte_order.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::testbed {
namespace {

constexpr std::uint8_t kMagic[4] = {'N', 'C', 'A', 'R'};

}  // namespace

const char* name(AirDecodeError error) {
  switch (error) {
    case AirDecodeError::truncated:
      return "truncated";
    case AirDecodeError::bad_magic:
      return "bad_magic";
    case AirDecodeError::bad_version:
      return "bad_version";
    case AirDecodeError::bad_direction:
      return "bad_direction";
    case AirDecodeError::bad_airtime:
      return "bad_airtime";
    case AirDecodeError::trailing_bytes:
      return "trailing_bytes";
    case AirDecodeError::bad_frame:
      return "bad_frame";
  }
  return "unknown";
}

std::vector<std::uint8_t> encode(const AirEnvelope& envelope) {
  if (envelope.airtime_ns <= 0) throw std::invalid_argument("air envelope: airtime must be > 0 ns");
  if (envelope.added_delay_ns < 0)
    throw std::invalid_argument("air envelope: added delay must be >= 0 ns");
  if (envelope.time_ns < 0) throw std::invalid_argument("air envelope: time must be >= 0 ns");
  const std::vector<std::uint8_t> frame = mac::encode(envelope.frame);
  std::vector<std::uint8_t> out;
  out.reserve(air_header_bytes + frame.size());
  for (const std::uint8_t byte : kMagic) out.push_back(byte);
  bytes::put<std::uint8_t>(out, air_envelope_version);
  bytes::put<std::uint8_t>(out, static_cast<std::uint8_t>(envelope.direction));
  bytes::put<std::uint16_t>(out, envelope.radio);
  bytes::put<std::uint32_t>(out, envelope.sequence);
  bytes::put<std::int64_t>(out, envelope.airtime_ns);
  bytes::put<std::int64_t>(out, envelope.added_delay_ns);
  bytes::put<std::int64_t>(out, envelope.time_ns);
  bytes::put<std::uint16_t>(out, static_cast<std::uint16_t>(frame.size()));
  out.insert(out.end(), frame.begin(), frame.end());
  return out;
}

AirDecodeResult decode_air_envelope(std::span<const std::uint8_t> in) noexcept {
  if (in.size() < air_header_bytes) return AirDecodeError::truncated;
  for (std::size_t k = 0; k < 4; ++k) {
    if (in[k] != kMagic[k]) return AirDecodeError::bad_magic;
  }
  if (in[4] != air_envelope_version) return AirDecodeError::bad_version;
  if (in[5] != 1 && in[5] != 2) return AirDecodeError::bad_direction;
  AirEnvelope envelope;
  envelope.direction = static_cast<AirDirection>(in[5]);
  envelope.radio = bytes::get<std::uint16_t>(in, 6);
  envelope.sequence = bytes::get<std::uint32_t>(in, 8);
  envelope.airtime_ns = bytes::get<std::int64_t>(in, 12);
  envelope.added_delay_ns = bytes::get<std::int64_t>(in, 20);
  envelope.time_ns = bytes::get<std::int64_t>(in, 28);
  if (envelope.airtime_ns <= 0 || envelope.added_delay_ns < 0 || envelope.time_ns < 0)
    return AirDecodeError::bad_airtime;
  const std::size_t length = air_header_bytes + bytes::get<std::uint16_t>(in, 36);
  if (in.size() < length) return AirDecodeError::truncated;
  if (in.size() > length) return AirDecodeError::trailing_bytes;
  mac::DecodeResult frame = mac::decode(in.subspan(air_header_bytes));
  if (!frame.ok()) return AirDecodeError::bad_frame;
  envelope.frame = std::move(frame).frame();
  return envelope;
}

}  // namespace ncsmac::testbed
