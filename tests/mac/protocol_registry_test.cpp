// The registry: names are unique and findable, every entry is consistent with its mechanism
// (a policy exactly for the scheduled ones), and the paper's seven protocols are there.
#include "ncsmac/mac/protocol_registry.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace ncsmac::mac {
namespace {

TEST(ProtocolRegistry, NamesAreUniqueAndFindable) {
  std::set<std::string_view> names;
  for (const ProtocolInfo& protocol : registered_protocols()) {
    EXPECT_TRUE(names.insert(protocol.name).second) << protocol.name;
    EXPECT_EQ(find_protocol(protocol.name), &protocol);
  }
  EXPECT_EQ(find_protocol("token_ring"), nullptr);
  EXPECT_EQ(find_protocol(""), nullptr);
}

TEST(ProtocolRegistry, ThePapersSevenProtocolsInItsOrder) {
  std::string names;
  for (const ProtocolInfo& protocol : registered_protocols()) {
    names += std::string(protocol.name) + " ";
  }
  EXPECT_EQ(names, "aloha slotted_aloha adra round_robin mef wifresh pmef ");
  EXPECT_EQ(registered_protocol_names(), "aloha, slotted_aloha, adra, round_robin, mef, wifresh, pmef");
}

TEST(ProtocolRegistry, EntriesAreConsistentWithTheirMechanism) {
  for (const ProtocolInfo& protocol : registered_protocols()) {
    SCOPED_TRACE(std::string(protocol.name));
    EXPECT_FALSE(protocol.label.empty());
    EXPECT_FALSE(protocol.description.empty());
    EXPECT_FALSE(protocol.defaults.empty());
    // A policy exactly for the scheduled mechanisms.
    EXPECT_EQ(protocol.policy.empty(), !is_scheduled(protocol.mechanism));
    EXPECT_NE(std::string(name(protocol.mechanism)), "unknown");
  }
}

TEST(ProtocolRegistry, MechanismNames) {
  EXPECT_STREQ(name(Mechanism::beacon_schedule), "beacon_schedule");
  EXPECT_STREQ(name(Mechanism::polling), "polling");
  EXPECT_TRUE(is_scheduled(Mechanism::polling));
  EXPECT_FALSE(is_scheduled(Mechanism::adra));
}

}  // namespace
}  // namespace ncsmac::mac
