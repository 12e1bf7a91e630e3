// The gateway: the gateway MAC machine of the scenario's protocol (mac::ProtocolFactory,
// given each loop's error model) driven in real time from the epoch (start(0)), forwarding
// every update it delivers to its loop's controller as an `update` datagram. It measures each
// poll's round trip: from the poll going on the air to the end of the polled loop's data frame
// at the gateway. Runs until stopped.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/testbed/port_layout.hpp"
#include "ncsmac/testbed/process_report.hpp"
#include "ncsmac/testbed/machine_time.hpp"
#include "ncsmac/testbed/radio_transmitter.hpp"
#include "ncsmac/testbed/real_time_timer.hpp"
#include "ncsmac/testbed/sequence_gaps.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"

namespace ncsmac::testbed {

class GatewayProcess {
 public:
  GatewayProcess(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
                 const PortLayout& ports, const asio::ip::address& address);

  // Starts the machine at scenario time 0 (the epoch).
  void start();
  ProcessReport report() const;

 private:
  void on_datagram(std::span<const std::uint8_t> datagram);
  void after_call(TimeNs now);
  void on_sent(TimeNs start, const mac::Frame& frame);

  const TestbedClock& clock_;
  MachineTime machine_time_;
  const PortLayout& ports_;
  ProcessReport report_;
  std::vector<std::unique_ptr<ErrorModel>> error_models_;
  mac::ProtocolFactory factory_;
  std::unique_ptr<mac::GatewayMac> mac_;
  mac::MacActions actions_;
  std::vector<std::uint32_t> update_sequences_;   // per loop, of the forwarded updates
  std::vector<std::optional<TimeNs>> poll_sent_;  // per loop, the unanswered poll's start
  SequenceGaps gaps_;
  UdpEndpoint socket_;
  RadioTransmitter transmitter_;
  RealTimeTimer timer_;
  RealTimeTimer starter_;
};

}  // namespace ncsmac::testbed
