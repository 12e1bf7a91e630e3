#include "ncsmac/testbed/port_layout.hpp"

#include <gtest/gtest.h>

#include <set>

namespace ncsmac::testbed {
namespace {

TEST(PortLayout, EveryEndpointHasItsOwnPortWithinTheLayout) {
  const PortLayout ports(30000, 4);
  std::set<std::uint16_t> used{ports.air(), ports.gateway()};
  for (mac::LoopId i = 1; i <= 4; ++i) {
    used.insert(ports.radio(i));
    used.insert(ports.plant(i));
    used.insert(ports.controller(i));
  }
  EXPECT_EQ(used.size(), ports.size());
  EXPECT_EQ(*used.begin(), 30000);
  EXPECT_EQ(*used.rbegin(), 30000 + ports.size() - 1);
  EXPECT_EQ(ports.radio_or_gateway(0), ports.gateway());
  EXPECT_EQ(ports.radio_or_gateway(3), ports.radio(3));
}

TEST(PortLayout, RefusesPortsBeyond65535AndUnknownLoops) {
  EXPECT_THROW(PortLayout(65530, 4), std::invalid_argument);
  EXPECT_THROW(PortLayout(0, 4), std::invalid_argument);
  const PortLayout ports(30000, 4);
  EXPECT_THROW(static_cast<void>(ports.radio(0)), std::out_of_range);
  EXPECT_THROW(static_cast<void>(ports.plant(5)), std::out_of_range);
}

}  // namespace
}  // namespace ncsmac::testbed
