#include "ncsmac/testbed/pcap_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "byte_order.hpp"

namespace ncsmac::testbed {
namespace {

constexpr std::uint32_t kMagicNanoseconds = 0xa1b23c4d;

}  // namespace

PcapWriter::PcapWriter(const std::string& path, std::uint32_t linktype) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot create the capture file: " + std::strerror(errno));
  }
  std::vector<std::uint8_t> header;
  bytes::put<std::uint32_t>(header, kMagicNanoseconds);
  bytes::put<std::uint16_t>(header, 2);  // version 2.4
  bytes::put<std::uint16_t>(header, 4);
  bytes::put<std::int32_t>(header, 0);   // timestamps are UTC
  bytes::put<std::uint32_t>(header, 0);  // accuracy: unstated
  bytes::put<std::uint32_t>(header, pcap_snaplen_bytes);
  bytes::put<std::uint32_t>(header, linktype);
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size() ||
      std::fflush(file_) != 0) {
    std::fclose(file_);
    throw std::runtime_error(path + ": cannot write the capture file: " + std::strerror(errno));
  }
}

PcapWriter::~PcapWriter() {
  std::fclose(file_);
}

void PcapWriter::write(TimeNs timestamp, std::span<const std::uint8_t> packet) {
  if (timestamp < 0) throw std::invalid_argument(path_ + ": a packet before time 0");
  if (packet.size() > pcap_snaplen_bytes)
    throw std::invalid_argument(path_ + ": a packet longer than the snaplen");
  std::vector<std::uint8_t> record;
  record.reserve(16 + packet.size());
  bytes::put<std::uint32_t>(record, static_cast<std::uint32_t>(timestamp / kSecond));
  bytes::put<std::uint32_t>(record, static_cast<std::uint32_t>(timestamp % kSecond));
  bytes::put<std::uint32_t>(record, static_cast<std::uint32_t>(packet.size()));
  bytes::put<std::uint32_t>(record, static_cast<std::uint32_t>(packet.size()));
  record.insert(record.end(), packet.begin(), packet.end());
  if (std::fwrite(record.data(), 1, record.size(), file_) != record.size() ||
      std::fflush(file_) != 0) {
    throw std::runtime_error(path_ + ": cannot write the capture file: " + std::strerror(errno));
  }
  ++records_;
}

}  // namespace ncsmac::testbed
