// The virtual air as a process: envelopes from the radios and the gateway go into the
// VirtualAir as they arrive, and at each frame's end its deliveries go out as envelopes to
// the receivers' ports. Given a capture path, it also writes every frame at its end, with its
// start, airtime and outcome, to that pcap file (air_capture.hpp). Runs until stopped.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ncsmac/testbed/pcap_writer.hpp"
#include "ncsmac/testbed/port_layout.hpp"
#include "ncsmac/testbed/process_report.hpp"
#include "ncsmac/testbed/real_time_timer.hpp"
#include "ncsmac/testbed/sequence_gaps.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"
#include "ncsmac/testbed/virtual_air.hpp"

namespace ncsmac::testbed {

class AirProcess {
 public:
  AirProcess(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
             const PortLayout& ports, const asio::ip::address& address,
             const std::string& capture_path = {});

  ProcessReport report() const;

 private:
  void on_datagram(std::span<const std::uint8_t> datagram);
  // Moves the air on to `now` and sends what ended: deliveries, capture records.
  void advance(TimeNs now);

  const TestbedClock& clock_;
  const PortLayout& ports_;
  ProcessReport report_;
  VirtualAir air_;
  std::vector<AirDelivery> deliveries_;
  std::optional<PcapWriter> capture_;
  std::vector<AirFrameRecord> records_;  // of the frames just ended, for the capture
  std::vector<std::uint32_t> sequences_;  // per receiver
  SequenceGaps gaps_;
  UdpEndpoint socket_;
  RealTimeTimer timer_;
};

}  // namespace ncsmac::testbed
