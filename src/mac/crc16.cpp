#include "ncsmac/mac/crc16.hpp"

#include <boost/crc.hpp>

namespace ncsmac::mac {

std::uint16_t crc16_kermit(std::span<const std::uint8_t> bytes) {
  boost::crc_optimal<16, 0x1021, 0, 0, true, true> crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace ncsmac::mac
