// A pcap capture file (the classic libpcap format with nanosecond timestamps, magic
// 0xa1b23c4d, version 2.4), written by hand: a 24-byte global header, then per packet a
// 16-byte record header (seconds, nanoseconds, captured and original length) and its bytes.
// Everything little-endian. Each record is flushed as it is written, so a capture cut short
// (a process killed) holds every record written before.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>

#include "ncsmac/core/time.hpp"

namespace ncsmac::testbed {

// LINKTYPE_USER0: a link type for private use; the testbed's air capture (air_capture.hpp).
inline constexpr std::uint32_t pcap_linktype_user0 = 147;
// Longer packets are refused: libpcap readers reject snaplens above 256 KiB.
inline constexpr std::uint32_t pcap_snaplen_bytes = 262144;

class PcapWriter {
 public:
  // Creates (or truncates) `path` and writes the global header; std::runtime_error naming the
  // path when it cannot.
  PcapWriter(const std::string& path, std::uint32_t linktype);
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;
  ~PcapWriter();

  // One packet at `timestamp` ns (≥ 0); std::invalid_argument for a negative time or a packet
  // longer than the snaplen, std::runtime_error naming the path when the write fails.
  void write(TimeNs timestamp, std::span<const std::uint8_t> packet);
  std::uint64_t records() const { return records_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t records_ = 0;
};

}  // namespace ncsmac::testbed
