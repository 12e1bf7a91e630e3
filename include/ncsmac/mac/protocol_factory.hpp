// Builds the gateway machine and the node machines of a registered protocol
// (mac/protocol_registry.hpp) for one network, with no runtime of its own: the simulator, the
// real-time testbed and the GNU Radio blocks all make their machines here. Every default a
// protocol has (SA's p, ADRA's (δ, p), ...) is decided in the constructor, once; spec() then
// holds the values the machines run with.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/gateway_mac.hpp"
#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/mac/scheduling_policy.hpp"

namespace ncsmac::mac {

// What a MAC needs to know of the network besides its protocol.
struct MacNetwork {
  std::size_t loop_count = 0;                    // N: loops 1..N, 1..max_loop_id
  DurationNs sample_period = 10 * kMillisecond;  // T_s, > 0: the unit of the gateway's Δ̃
  // Each loop's own sampling period T_i (index loop − 1), the unit of its Δ̃, each ≥ T_s (the
  // network's is the shortest: the beacon schedule predicts one slot per T_s); empty: every
  // loop at T_s.
  std::vector<DurationNs> loop_sample_periods{};
};

// Makes a fresh scheduling policy that is not in the registry (mac/policy_registry.hpp), for
// instance one written in Python (python/): one per gateway, as the registry's are.
using PolicyMaker = std::function<std::unique_ptr<SchedulingPolicy>()>;

class ProtocolFactory {
 public:
  // ModelError (a std::invalid_argument) naming the scenario key, protocol.FIELD, for an
  // unregistered protocol or policy, a policy on a random-access protocol, or an impossible value:
  // p outside [0, 1], δ < 1, a frame length outside 1..max_frame_length_slots, a slot that is
  // not a whole number of µs, a non-positive duration, N outside 1..max_loop_id.
  ProtocolFactory(ProtocolSpec spec, MacNetwork network);
  // The same with the gateways' policy made by `custom_policy` in place of a registered one:
  // spec.policy is ignored and then holds the made policy's name(); ModelError on
  // protocol.policy for a random-access protocol.
  ProtocolFactory(ProtocolSpec spec, MacNetwork network, PolicyMaker custom_policy);

  const ProtocolInfo& protocol() const { return *protocol_; }
  // The spec with its defaults decided: access_probability set for SA and ADRA,
  // age_threshold for ADRA.
  const ProtocolSpec& spec() const { return spec_; }
  const MacNetwork& network() const { return network_; }
  // Whether the gateway needs each loop's error model (a policy ranking by MSE or nMSE).
  bool needs_error_models() const;

  // error_models: one per loop (index loop − 1), outliving the gateway; required when
  // needs_error_models(), else may be empty.
  std::unique_ptr<GatewayMac> make_gateway(std::vector<const ErrorModel*> error_models) const;
  // Loop `loop`'s node, 1..N; `random` is its own stream, e.g. (seed, mac_node, loop).
  std::unique_ptr<NodeMac> make_node(LoopId loop, RandomStream random) const;

 private:
  // A fresh policy for a gateway: the custom one, or the registered spec_.policy.
  std::unique_ptr<SchedulingPolicy> make_policy() const;

  ProtocolSpec spec_;
  MacNetwork network_;
  const ProtocolInfo* protocol_ = nullptr;
  PolicyMaker custom_policy_;
};

}  // namespace ncsmac::mac
