// One loop's controller in real time, with the simulator's semantics (control/control_loop.hpp,
// docs/architecture.md "Time and order within a sampling instant"): at each sampling instant t
// it forms x̂[t] from the freshest update with ν < t the gateway forwarded (paper eq.
// estimator), sends u[t] = −L x̂[t] to the plant (eq. controllaw) and, once the plant's truth
// x[t] is in, records the KPIs of step t (AoI, MSE and nMSE of the AoI, ‖x − x̂‖², the LQG
// stage cost) in the evaluation window. An update with ν ≥ t that arrives before instant t is
// held until the estimate of step ν + 1 may use it. It also measures each update's delay from
// its sampling instant ν to its arrival and the interval between consecutive updates'
// arrivals (an outage upstream, a radio, the gateway or the air down, shows as one long
// interval while the AoI grows), and rejects (counts) a message whose step lies beyond
// the next instant but one, which no plant on this loop's instants sends. It ends after step
// step_count − 1's KPIs (or when its truth does not come within one sampling period).
#pragma once

#include <chrono>
#include <deque>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/control/remote_estimator.hpp"
#include "ncsmac/testbed/app_protocol.hpp"
#include "ncsmac/testbed/port_layout.hpp"
#include "ncsmac/testbed/process_report.hpp"
#include "ncsmac/testbed/real_time_timer.hpp"
#include "ncsmac/testbed/sequence_gaps.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/udp_endpoint.hpp"

namespace ncsmac::testbed {

class ControllerProcess {
 public:
  ControllerProcess(asio::io_context& io, const TestbedSetup& setup, const TestbedClock& clock,
                    const PortLayout& ports, const asio::ip::address& address, mac::LoopId loop,
                    std::function<void()> done);

  void start();
  ProcessReport report() const;

 private:
  struct Pending {
    Step age = 0;
    Vector estimate, input;
  };
  void on_instant(TimeNs now);
  void on_datagram(std::span<const std::uint8_t> datagram);
  void record_ready();
  void finish();

  const TestbedSetup& setup_;
  const TestbedClock& clock_;
  const PortLayout& ports_;
  mac::LoopId loop_;
  std::function<void()> done_;
  ProcessReport report_;
  const TestbedLoop& model_;
  ErrorModel error_model_;
  RemoteEstimator estimator_;
  LoopMetrics metrics_;
  Step next_step_ = 0;               // the step the next instant controls
  std::deque<AppMessage> held_;      // updates with ν ≥ next_step_
  std::map<Step, Pending> pending_;  // controlled steps waiting for their truth
  std::map<Step, Vector> truths_;    // truths waiting for their step's control
  std::uint32_t input_sequence_ = 0;
  bool finished_ = false;
  SequenceGaps gaps_;
  std::optional<std::chrono::steady_clock::time_point> last_update_arrival_;
  UdpEndpoint socket_;
  RealTimeTimer timer_;
  RealTimeTimer give_up_;
};

}  // namespace ncsmac::testbed
