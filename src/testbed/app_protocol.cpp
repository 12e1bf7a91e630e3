#include "ncsmac/testbed/app_protocol.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "byte_order.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::testbed {
namespace {

constexpr std::uint8_t kMagic[4] = {'N', 'C', 'A', 'P'};

}  // namespace

const char* name(AppMessageType type) {
  switch (type) {
    case AppMessageType::sample:
      return "sample";
    case AppMessageType::truth:
      return "truth";
    case AppMessageType::update:
      return "update";
    case AppMessageType::input:
      return "input";
  }
  return "unknown";
}

const char* name(AppDecodeError error) {
  switch (error) {
    case AppDecodeError::truncated:
      return "truncated";
    case AppDecodeError::bad_magic:
      return "bad_magic";
    case AppDecodeError::bad_version:
      return "bad_version";
    case AppDecodeError::bad_type:
      return "bad_type";
    case AppDecodeError::bad_loop:
      return "bad_loop";
    case AppDecodeError::bad_count:
      return "bad_count";
    case AppDecodeError::trailing_bytes:
      return "trailing_bytes";
  }
  return "unknown";
}

std::vector<std::uint8_t> encode(const AppMessage& message) {
  if (message.loop_id == mac::no_loop || message.loop_id > mac::wire_max_loop_id) {
    throw std::invalid_argument(fmt::format("app message: loop id {} outside 1..{}",
                                            message.loop_id, mac::wire_max_loop_id));
  }
  if (message.values.empty()) throw std::invalid_argument("app message: no values (1..16 allowed)");
  std::vector<std::uint8_t> out;
  out.reserve(app_header_bytes + 8 * message.values.size());
  for (const std::uint8_t byte : kMagic) out.push_back(byte);
  bytes::put<std::uint8_t>(out, app_protocol_version);
  bytes::put<std::uint8_t>(out, static_cast<std::uint8_t>(message.type));
  bytes::put<std::uint16_t>(out, static_cast<std::uint16_t>(message.loop_id));
  bytes::put<std::uint32_t>(out, message.sequence);
  bytes::put<std::int64_t>(out, message.step);
  bytes::put<std::int64_t>(out, message.sent_ns);
  bytes::put<std::uint16_t>(out, static_cast<std::uint16_t>(message.values.size()));
  for (const double v : message.values) bytes::put<double>(out, v);
  return out;
}

AppDecodeResult decode_app_message(std::span<const std::uint8_t> in) noexcept {
  if (in.size() < app_header_bytes) return AppDecodeError::truncated;
  for (std::size_t k = 0; k < 4; ++k) {
    if (in[k] != kMagic[k]) return AppDecodeError::bad_magic;
  }
  if (in[4] != app_protocol_version) return AppDecodeError::bad_version;
  const std::uint8_t type = in[5];
  if (type < 1 || type > 4) return AppDecodeError::bad_type;
  AppMessage message;
  message.type = static_cast<AppMessageType>(type);
  message.loop_id = bytes::get<std::uint16_t>(in, 6);
  if (message.loop_id == mac::no_loop || message.loop_id > mac::wire_max_loop_id)
    return AppDecodeError::bad_loop;
  const auto count = bytes::get<std::uint16_t>(in, 28);
  if (count == 0 || count > app_max_entries) return AppDecodeError::bad_count;
  const std::size_t length = app_header_bytes + 8 * static_cast<std::size_t>(count);
  if (in.size() < length) return AppDecodeError::truncated;
  if (in.size() > length) return AppDecodeError::trailing_bytes;
  message.sequence = bytes::get<std::uint32_t>(in, 8);
  message.step = bytes::get<std::int64_t>(in, 12);
  message.sent_ns = bytes::get<std::int64_t>(in, 20);
  for (std::size_t k = 0; k < count; ++k)
    message.values.push_back(bytes::get<double>(in, app_header_bytes + 8 * k));
  return message;
}

}  // namespace ncsmac::testbed
