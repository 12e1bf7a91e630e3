#include "ncsmac/mac/protocol_registry.hpp"

#include <array>

namespace ncsmac::mac {
namespace {

constexpr std::array<ProtocolInfo, 7> kProtocols = {{
    {"aloha", "ALOHA", Mechanism::pure_aloha, "",
     "pure ALOHA: every sample is sent at once, without slots or ACKs",
     "none"},
    {"slotted_aloha", "SA", Mechanism::slotted_aloha, "",
     "slotted ALOHA: send the buffered update with probability p at each slot start "
     "(eq. AoISA)",
     "p = 1/N, the age-optimal access probability"},
    {"adra", "ADRA", Mechanism::adra, "",
     "age-dependent random access: slotted ALOHA for nodes whose estimated AoI is at least "
     "delta, the AoI learnt from the gateway's ACKs (eq. adrathreshold)",
     "(delta, p): the optimum of the ADRA formula with delta <= 1.5 N and p <= 1 - 1/N; with "
     "delta given, the p minimising the formula; initial ages staggered over [0, delta)"},
    {"round_robin", "RR", Mechanism::beacon_schedule, "round_robin",
     "round robin: the beacon gives the slots to the loops in id order, continuing across "
     "frames (eq. roundrobin)",
     "none"},
    {"mef", "MEF", Mechanism::beacon_schedule, "mef",
     "maximum error first: the beacon's schedule is filled greedily by the largest predicted "
     "error metric (eq. mef)",
     "metric nmse"},
    {"wifresh", "WiFresh", Mechanism::polling, "wifresh",
     "WiFresh: poll the loop of largest channel reliability times estimated AoI "
     "(eq. wifresh, eq. channelrel)",
     "none"},
    {"pmef", "pMEF", Mechanism::polling, "pmef",
     "polling maximum error first: poll the loop of largest channel reliability times "
     "normalised MSE at its estimated AoI (eq. polmef, eq. normalizedMSE)",
     "metric nmse"},
}};

}  // namespace

const char* name(Mechanism mechanism) {
  switch (mechanism) {
    case Mechanism::pure_aloha:
      return "pure_aloha";
    case Mechanism::slotted_aloha:
      return "slotted_aloha";
    case Mechanism::adra:
      return "adra";
    case Mechanism::beacon_schedule:
      return "beacon_schedule";
    case Mechanism::polling:
      return "polling";
  }
  return "unknown";
}

bool is_scheduled(Mechanism mechanism) {
  return mechanism == Mechanism::beacon_schedule || mechanism == Mechanism::polling;
}

std::span<const ProtocolInfo> registered_protocols() {
  return kProtocols;
}

const ProtocolInfo* find_protocol(std::string_view name) {
  for (const ProtocolInfo& info : kProtocols) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

std::string registered_protocol_names() {
  std::string names;
  for (const ProtocolInfo& info : kProtocols) {
    if (!names.empty()) names += ", ";
    names += info.name;
  }
  return names;
}

}  // namespace ncsmac::mac
