#include "driver_network.hpp"

#include <algorithm>
#include <queue>
#include <tuple>
#include <variant>

#include "ncsmac/testbed/app_protocol.hpp"

namespace ncsmac::radio::testing {
namespace {

struct InFlight {
  TimeNs arrival;
  std::uint64_t order;  // sending order breaks ties: the run is one total order
  int sender;           // 0 the gateway, i loop i's node
  std::vector<std::uint8_t> bytes;
  bool operator>(const InFlight& other) const {
    return std::tie(arrival, order) > std::tie(other.arrival, other.order);
  }
};

std::vector<std::uint8_t> sample_bytes(mac::LoopId loop, Step step) {
  testbed::AppMessage sample;
  sample.type = testbed::AppMessageType::sample;
  sample.loop_id = loop;
  sample.sequence = static_cast<std::uint32_t>(step);
  sample.step = step;
  sample.values = {static_cast<double>(step), -1.0};
  return testbed::encode(sample);
}

}  // namespace

NetworkResult run_driver_network(const MacBlockConfig& config, DurationNs airtime,
                                 DurationNs sample_phase, TimeNs duration) {
  const std::size_t n = config.network.loop_count;
  GatewayDriver gateway(config, error_models_of({"easy"}, n));
  std::vector<NodeDriver> nodes;
  for (std::size_t i = 1; i <= n; ++i) nodes.emplace_back(config, static_cast<int>(i));
  std::priority_queue<InFlight, std::vector<InFlight>, std::greater<>> air;
  std::uint64_t order = 0;
  NetworkResult result;
  result.updates_per_loop.assign(n, 0);
  std::vector<std::optional<Step>> last_step(n);

  DriverOutput out;
  const auto send = [&](TimeNs now, int sender) {
    for (auto& frame : out.phy) air.push({now + airtime, order++, sender, std::move(frame)});
    for (const AppDatagram& datagram : out.app) {
      const auto decoded = testbed::decode_app_message(datagram.bytes);
      const auto& update = std::get<testbed::AppMessage>(decoded);
      ++result.updates_per_loop.at(update.loop_id - 1);
      std::optional<Step>& last = last_step[update.loop_id - 1];
      if (last && update.step < *last) ++result.stale_updates;
      last = update.step;
    }
    out.clear();
  };

  Step next_step = 0;
  while (true) {
    // The earliest of: a frame's arrival, the next sampling instant, a driver's wakeup.
    TimeNs now = sample_phase + next_step * config.network.sample_period;
    if (!air.empty()) now = std::min(now, air.top().arrival);
    if (const auto w = gateway.next_wakeup()) now = std::min(now, *w);
    for (const NodeDriver& node : nodes) {
      if (const auto w = node.next_wakeup()) now = std::min(now, *w);
    }
    if (now >= duration) break;
    if (!air.empty() && air.top().arrival == now) {
      InFlight frame = air.top();
      air.pop();
      if (frame.sender != 0) {
        gateway.on_phy_frame(now, frame.bytes, out);
        send(now, 0);
      }
      for (NodeDriver& node : nodes) {
        if (static_cast<int>(node.loop()) == frame.sender) continue;
        node.on_phy_frame(now, frame.bytes, out);
        send(now, node.loop());
      }
    } else if (now == sample_phase + next_step * config.network.sample_period) {
      for (NodeDriver& node : nodes) {
        node.on_app_datagram(now, sample_bytes(node.loop(), next_step), out);
        send(now, node.loop());
      }
      ++next_step;
    } else if (gateway.next_wakeup() == now) {
      gateway.on_timer(now, out);
      send(now, 0);
    } else {
      for (NodeDriver& node : nodes) {
        if (node.next_wakeup() != now) continue;
        node.on_timer(now, out);
        send(now, node.loop());
      }
    }
  }
  result.gateway = gateway.mac_stats();
  result.rejected = gateway.counters().phy_rejected;
  for (const NodeDriver& node : nodes) {
    result.rejected += node.counters().app_rejected + node.counters().phy_rejected;
  }
  return result;
}

}  // namespace ncsmac::radio::testing
