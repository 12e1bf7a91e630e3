// attach_protocol builds the right machines per protocol; adra_parameters' defaults and δ
// convention; the ProtocolSpec names.
#include "ncsmac/sim/protocol_factory.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "ncsmac/mac/adra_node.hpp"
#include "ncsmac/mac/aloha_node.hpp"
#include "ncsmac/mac/beacon_schedule_gateway.hpp"
#include "ncsmac/mac/beacon_schedule_node.hpp"
#include "ncsmac/mac/polling_gateway.hpp"
#include "ncsmac/mac/polling_node.hpp"
#include "ncsmac/mac/random_access_gateway.hpp"
#include "ncsmac/mac/slotted_aloha_node.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::all_protocols;
using testing::make_config;
using testing::spec_of;

struct Machines {
  std::vector<std::unique_ptr<ErrorModel>> models;  // the gateway keeps pointers to them
  std::unique_ptr<mac::NodeMac> node;
  std::unique_ptr<mac::GatewayMac> gateway;
};

Machines build(const SimulationConfig& config, mac::LoopId loop = 2) {
  GatewayContext context;
  context.loop_count = config.loops.size();
  context.sample_period = config.sample_period;
  Machines machines;
  for (const LoopSetup& l : config.loops) {
    machines.models.push_back(std::make_unique<ErrorModel>(l.system.A(), l.system.sigma()));
    context.error_models.push_back(machines.models.back().get());
  }
  machines.node = config.make_node(loop, RandomStream(1, StreamPurpose::mac_node, loop));
  machines.gateway = config.make_gateway(context, RandomStream(1, StreamPurpose::mac_gateway, 0));
  return machines;
}

template <typename Node, typename Gateway>
void expect_machines(ProtocolName name) {
  SCOPED_TRACE(std::string(to_string(name)));
  const SimulationConfig config = make_config(4, spec_of(name), "lab");
  ASSERT_TRUE(config.make_node);
  ASSERT_TRUE(config.make_gateway);
  const Machines m = build(config);
  EXPECT_NE(dynamic_cast<Node*>(m.node.get()), nullptr);
  EXPECT_NE(dynamic_cast<Gateway*>(m.gateway.get()), nullptr);
  EXPECT_EQ(m.node->loop(), 2);
}

TEST(ProtocolFactory, EachProtocolGetsItsMachines) {
  expect_machines<mac::AlohaNode, mac::RandomAccessGateway>(ProtocolName::aloha);
  expect_machines<mac::SlottedAlohaNode, mac::RandomAccessGateway>(ProtocolName::slotted_aloha);
  expect_machines<mac::AdraNode, mac::RandomAccessGateway>(ProtocolName::adra);
  expect_machines<mac::BeaconScheduleNode, mac::BeaconScheduleGateway>(ProtocolName::round_robin);
  expect_machines<mac::BeaconScheduleNode, mac::BeaconScheduleGateway>(ProtocolName::mef);
  expect_machines<mac::PollingNode, mac::PollingGateway>(ProtocolName::wifresh);
  expect_machines<mac::PollingNode, mac::PollingGateway>(ProtocolName::pmef);
}

TEST(ProtocolFactory, NoLoopsThrows) {
  SimulationConfig config;
  EXPECT_THROW(attach_protocol(spec_of(ProtocolName::round_robin), config), std::invalid_argument);
}

// Impossible values are rejected (when the machines are built at the latest).
TEST(ProtocolFactory, ImpossibleValuesThrow) {
  SimulationConfig config = make_config(3, spec_of(ProtocolName::round_robin));
  ProtocolSpec sa = spec_of(ProtocolName::slotted_aloha);
  sa.access_probability = 1.5;
  EXPECT_THROW(
      {
        attach_protocol(sa, config);
        build(config);
      },
      std::invalid_argument);
  ProtocolSpec adra = spec_of(ProtocolName::adra);
  adra.age_threshold = 0;
  adra.access_probability = 0.3;
  EXPECT_THROW(
      {
        attach_protocol(adra, config);
        build(config);
      },
      std::invalid_argument);
}

TEST(ProtocolFactory, ImpossibleValuesThrowBeforeAnyMachineIsBuilt) {
  SimulationConfig config = make_config(3, spec_of(ProtocolName::round_robin));
  ProtocolSpec sa = spec_of(ProtocolName::slotted_aloha);
  sa.access_probability = 1.5;
  EXPECT_THROW(attach_protocol(sa, config), std::invalid_argument);
  sa.access_probability = -0.1;
  EXPECT_THROW(attach_protocol(sa, config), std::invalid_argument);
  ProtocolSpec adra = spec_of(ProtocolName::adra);
  adra.age_threshold = 0;
  EXPECT_THROW(attach_protocol(adra, config), std::invalid_argument);
  ProtocolSpec rr = spec_of(ProtocolName::round_robin);
  rr.frame_length_slots = 0;
  EXPECT_THROW(attach_protocol(rr, config), std::invalid_argument);
  ProtocolSpec polling = spec_of(ProtocolName::pmef);
  polling.poll_timeout = 0;
  EXPECT_THROW(attach_protocol(polling, config), std::invalid_argument);
}

TEST(AdraParameters, DefaultsAreTheCappedOptimumWithTheNodeOffset) {
  for (const int n : {3, 5, 10}) {
    const theory::AdraOptimum optimum = theory::adra_optimum(n);
    const AdraParameters p = adra_parameters(spec_of(ProtocolName::adra), static_cast<std::size_t>(n));
    EXPECT_EQ(p.age_threshold, optimum.delta + 1);  // node δ = theory δ + 1
    EXPECT_EQ(p.access_probability, optimum.p);
    EXPECT_LE(optimum.delta, 3 * n / 2);
  }
}

TEST(AdraParameters, TwoLoopsKeepTheAccessProbabilityAtMostOneHalf) {
  // The formula's optimum for N = 2 is p = 1, which jams; the default keeps p ≤ 1 − 1/N and
  // is then the formula's best such point (checked on a grid here, independently).
  const AdraParameters p = adra_parameters(spec_of(ProtocolName::adra), 2);
  EXPECT_LE(p.access_probability, 0.5);
  EXPECT_GT(p.access_probability, 0.0);
  const double chosen = theory::adra_mean_aoi(2, p.age_threshold - 1, p.access_probability);
  for (int delta = 1; delta <= 3; ++delta) {
    for (double q = 0.05; q <= 0.5; q += 0.05) {
      EXPECT_LE(chosen, theory::adra_mean_aoi(2, delta, q) + 1e-9) << delta << " " << q;
    }
  }
  EXPECT_LT(chosen, theory::slotted_aloha_mean_aoi(2, 0.5));
}

TEST(AdraParameters, ExplicitValuesGoToTheNodeAndAThresholdAloneGetsItsBestP) {
  ProtocolSpec spec = spec_of(ProtocolName::adra);
  spec.age_threshold = 4;
  spec.access_probability = 0.25;
  const AdraParameters both = adra_parameters(spec, 5);
  EXPECT_EQ(both.age_threshold, 4);
  EXPECT_EQ(both.access_probability, 0.25);
  const theory::AdraOptimum optimum = theory::adra_optimum(5);
  ProtocolSpec only_delta = spec_of(ProtocolName::adra);
  only_delta.age_threshold = 4;
  EXPECT_EQ(adra_parameters(only_delta, 5).age_threshold, 4);
  // p: the best for that δ (theory δ = 3) on a grid of step 0.8 / 1000 in (0, 1 − 1/N].
  const double p_for_delta = adra_parameters(only_delta, 5).access_probability;
  EXPECT_GT(p_for_delta, 0.0);
  EXPECT_LE(p_for_delta, 0.8);
  for (const double other : {p_for_delta - 0.0008, p_for_delta + 0.0008, 0.1, 0.5, 0.8}) {
    if (other <= 0.0 || other > 0.8) continue;
    EXPECT_LE(theory::adra_mean_aoi(5, 3, p_for_delta), theory::adra_mean_aoi(5, 3, other)) << other;
  }
  ProtocolSpec only_p = spec_of(ProtocolName::adra);
  only_p.access_probability = 0.25;
  EXPECT_EQ(adra_parameters(only_p, 5).age_threshold, optimum.delta + 1);
  EXPECT_EQ(adra_parameters(only_p, 5).access_probability, 0.25);
}

TEST(ProtocolSpec, NamesRoundTrip) {
  for (const ProtocolName name : all_protocols()) {
    EXPECT_EQ(parse_protocol_name(to_string(name)), name);
  }
  EXPECT_EQ(to_string(ProtocolName::slotted_aloha), "slotted_aloha");
  EXPECT_EQ(to_string(ProtocolName::round_robin), "round_robin");
  EXPECT_FALSE(parse_protocol_name("tdma").has_value());
  for (const ErrorMetric metric : {ErrorMetric::nmse, ErrorMetric::mse, ErrorMetric::age}) {
    EXPECT_EQ(parse_error_metric(to_string(metric)), metric);
  }
  EXPECT_FALSE(parse_error_metric("cost").has_value());
}

}  // namespace
}  // namespace ncsmac::sim
