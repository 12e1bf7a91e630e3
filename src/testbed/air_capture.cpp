#include "ncsmac/testbed/air_capture.hpp"

#include "byte_order.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::testbed {

std::vector<std::uint8_t> encode_capture(const AirFrameRecord& record) {
  const std::vector<std::uint8_t> frame = mac::encode(record.frame);
  std::vector<std::uint8_t> out;
  out.reserve(air_capture_header_bytes + 2 * record.receivers.size() + frame.size());
  bytes::put<std::uint8_t>(out, air_capture_version);
  bytes::put<std::uint8_t>(out, static_cast<std::uint8_t>(record.outcome));
  bytes::put<std::uint16_t>(out, record.sender);
  bytes::put<std::int64_t>(out, record.airtime);
  bytes::put<std::uint16_t>(out, static_cast<std::uint16_t>(record.receivers.size()));
  for (const std::uint16_t receiver : record.receivers) bytes::put<std::uint16_t>(out, receiver);
  out.insert(out.end(), frame.begin(), frame.end());
  return out;
}

}  // namespace ncsmac::testbed
