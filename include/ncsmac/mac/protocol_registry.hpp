// The registered MAC protocols: every protocol a scenario can name, with its mechanism, its
// scheduling policy and what the factory decides for it (paper section "MAC Protocols"). The
// scenario validation, the protocol factory, the contract test, the benchmarks, `ncsmac
// protocols` and the result store (and through it the Python figure tools) all read this one
// list; a new protocol is one entry here and, if it needs one, a case in the factory.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace ncsmac::mac {

// How the channel is shared (architecture: random access / beacon schedule / polling).
enum class Mechanism {
  pure_aloha,       // send each update at once, no slots
  slotted_aloha,    // send with probability p at each slot start (slots from beacons)
  adra,             // slotted ALOHA gated by an age threshold δ, ACKs from the gateway
  beacon_schedule,  // the gateway's beacon gives every slot of a frame to one loop
  polling,          // the gateway polls one loop at a time, asynchronously
};

// "pure_aloha", "slotted_aloha", "adra", "beacon_schedule", "polling".
const char* name(Mechanism mechanism);
// Random access (each node decides by chance) or scheduled (the gateway decides).
bool is_scheduled(Mechanism mechanism);

struct ProtocolInfo {
  std::string_view name;         // the scenario's protocol.name, e.g. "pmef"
  std::string_view label;        // as the paper writes it, e.g. "pMEF"
  Mechanism mechanism;
  // The scheduling policy's name (mac/policy_registry.hpp, whose entry says whether
  // protocol.metric applies); empty for random access.
  std::string_view policy;
  std::string_view description;  // one sentence, with the paper's equation
  std::string_view defaults;     // what the factory decides when the scenario leaves it out
};

// Every registered protocol, in the paper's order (random access first).
std::span<const ProtocolInfo> registered_protocols();
// The protocol named `name`, or nullptr.
const ProtocolInfo* find_protocol(std::string_view name);
// "aloha, slotted_aloha, ...": the names, for error messages.
std::string registered_protocol_names();

}  // namespace ncsmac::mac
