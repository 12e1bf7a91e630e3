// One loop's radio: the node MAC machine of the scenario's protocol (mac::ProtocolFactory,
// unchanged) driven in real time. Samples from the plant become status updates
// (handle_update), frames the air delivers go to handle_frame, and handle_timer runs at
// next_wakeup(), re-read after every call; frames the machine asks for go to the air by the
// RadioTransmitter. Runs until stopped.
#pragma once

#include <cstdint>
#include <memory>

#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/node_mac.hpp"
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

class NodeRadioProcess {
 public:
  NodeRadioProcess(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
                   const PortLayout& ports, const asio::ip::address& address, mac::LoopId loop);

  ProcessReport report() const;

 private:
  void on_datagram(std::span<const std::uint8_t> datagram);
  void after_call(TimeNs now);

  const TestbedSetup& setup_;
  const TestbedClock& clock_;
  MachineTime machine_time_;
  mac::LoopId loop_;
  ProcessReport report_;
  mac::ProtocolFactory factory_;
  std::unique_ptr<mac::NodeMac> mac_;
  mac::MacActions actions_;
  std::uint32_t update_sequence_ = 0;
  SequenceGaps gaps_;
  UdpEndpoint socket_;
  RadioTransmitter transmitter_;
  RealTimeTimer timer_;
};

}  // namespace ncsmac::testbed
