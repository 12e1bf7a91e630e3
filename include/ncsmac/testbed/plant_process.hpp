// One loop's plant in real time (paper, "Design and Implementation": a digital representation
// of the control sub-system, a process beside its radio). At each sampling instant t
// (the loop's phase + t·T_s, as in the simulator) it moves to x[t] = A x[t−1] + B u + w[t−1]
// with the input u[t−1] the controller sent, sends the sample (t, x[t]) to its radio and the
// truth (t, x[t]) to its controller, and counts the sampling instant's lateness.
//
// Actuation rule: u[t−1] must arrive before instant t. If it has not, the plant applies the
// last input it applied (zero before the first) and counts the step in inputs_missed; an input
// that arrives after its instant counts in inputs_late and is not applied.
// The plant ends after sending step step_count − 1.
#pragma once

#include <cstdint>
#include <functional>
#include <map>

#include "ncsmac/control/plant.hpp"
#include "ncsmac/testbed/app_protocol.hpp"
#include "ncsmac/testbed/port_layout.hpp"
#include "ncsmac/testbed/process_report.hpp"
#include "ncsmac/testbed/real_time_timer.hpp"
#include "ncsmac/testbed/sequence_gaps.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"

namespace ncsmac::testbed {

class PlantProcess {
 public:
  // `done` is called once, after the last sample.
  PlantProcess(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
               const PortLayout& ports, const asio::ip::address& address, mac::LoopId loop,
               std::function<void()> done);

  void start();
  ProcessReport report() const;

 private:
  void on_instant(TimeNs instant);
  void on_datagram(std::span<const std::uint8_t> datagram);

  const TestbedSetup& setup_;
  const TestbedClock& clock_;
  const PortLayout& ports_;
  mac::LoopId loop_;
  std::function<void()> done_;
  ProcessReport report_;
  Plant plant_;
  Vector applied_;  // the input applied at the last advance
  // Inputs received for steps ≥ next_step_ − 1, by step: the controller's u[t] may arrive
  // just before or just after this plant's instant t (both run on the same instants).
  std::map<Step, Vector> received_;
  Step next_step_ = 0;  // the step the next instant samples
  std::uint32_t sample_sequence_ = 0, truth_sequence_ = 0;
  SequenceGaps gaps_;
  UdpEndpoint socket_;
  RealTimeTimer timer_;
};

}  // namespace ncsmac::testbed
