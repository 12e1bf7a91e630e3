// What a node_mac or gateway_mac block needs to make its machine with mac::ProtocolFactory,
// from the block's parameters as GNU Radio Companion or Python give them: the protocol's name
// and an option string, the network (N, T_s), the seed and repetition of the machines' random
// streams and, for the gateway, the loop classes whose error models MEF and pMEF rank by.
//
// The option string holds the scenario file's [protocol] keys (docs/experiments.md) as
// `key=value` pairs separated by spaces or commas, e.g. "slot_ms=10 poll_timeout_ms=12".
// Values are checked for their type here and for their range by the protocol factory, which
// names the key (protocol.KEY) in its ModelError.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/mac/protocol_spec.hpp"

namespace ncsmac::radio {

// The keys the option string may hold, in the order error messages list them.
inline constexpr std::string_view kProtocolOptionKeys[] = {"policy",
                                                           "metric",
                                                           "access_probability",
                                                           "age_threshold",
                                                           "stagger_initial_ages",
                                                           "frame_length_slots",
                                                           "slot_ms",
                                                           "poll_timeout_ms",
                                                           "reliability_window_ms",
                                                           "queue"};

// The spec of protocol `name` with the options applied. std::invalid_argument naming the
// block parameter ("protocol" or "options"), the key and what is allowed, for an unknown
// protocol, a malformed pair, an unknown key or a value of the wrong type.
mac::ProtocolSpec parse_protocol_spec(const std::string& name, std::string_view options);

struct MacBlockConfig {
  mac::ProtocolSpec protocol;
  mac::MacNetwork network;
  std::uint64_t seed = 1;
  std::uint64_t repetition = 0;
};

// The config of a block: std::invalid_argument naming the parameter for N outside
// 1..max_loop_id or a sample period that is not positive; the factory's ModelError for a
// protocol value out of range.
MacBlockConfig make_mac_block_config(const std::string& protocol, std::string_view options,
                                     int loop_count, double sample_period_ms, std::uint64_t seed,
                                     std::uint64_t repetition);

// The gateway's error models, one per loop: `loop_classes` names a built-in loop class
// (control/loop_catalogue.hpp) for every loop, or one for all of them. std::invalid_argument
// naming the parameter "loop_classes" and the allowed names otherwise.
std::vector<std::unique_ptr<ErrorModel>> error_models_of(
    const std::vector<std::string>& loop_classes, std::size_t loop_count);

}  // namespace ncsmac::radio
