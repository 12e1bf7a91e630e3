// ProtocolFactory builds the right machines for every registered protocol, decides each
// default once (SA's p = 1/N, ADRA's capped optimum and its δ convention) and rejects
// impossible values with the field's name.
#include "ncsmac/mac/protocol_factory.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/mac/adra_node.hpp"
#include "ncsmac/mac/aloha_node.hpp"
#include "ncsmac/mac/beacon_schedule_gateway.hpp"
#include "ncsmac/mac/beacon_schedule_node.hpp"
#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/mac/polling_gateway.hpp"
#include "ncsmac/mac/polling_node.hpp"
#include "ncsmac/mac/random_access_gateway.hpp"
#include "ncsmac/mac/slotted_aloha_node.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"

namespace ncsmac::mac {
namespace {

ProtocolSpec spec_of(const std::string& name) {
  ProtocolSpec spec;
  spec.name = name;
  return spec;
}

ProtocolFactory factory_of(const ProtocolSpec& spec, std::size_t loops = 4) {
  return ProtocolFactory(spec, MacNetwork{loops, 10 * kMillisecond});
}

// Scalar error models (A = 1.1, Σ = 1), one per loop, for the policies that rank by them.
struct ErrorModels {
  explicit ErrorModels(std::size_t loops) {
    Matrix a(1, 1);
    a << 1.1;
    Matrix sigma(1, 1);
    sigma << 1.0;
    model = std::make_unique<ErrorModel>(a, sigma);
    pointers.assign(loops, model.get());
  }
  std::unique_ptr<ErrorModel> model;
  std::vector<const ErrorModel*> pointers;
};

template <typename Node, typename Gateway>
void expect_machines(const std::string& name) {
  SCOPED_TRACE(name);
  const ProtocolFactory factory = factory_of(spec_of(name));
  ErrorModels models(4);
  const std::unique_ptr<NodeMac> node = factory.make_node(2, RandomStream(1, StreamPurpose::mac_node, 2));
  const std::unique_ptr<GatewayMac> gateway = factory.make_gateway(models.pointers);
  EXPECT_NE(dynamic_cast<Node*>(node.get()), nullptr);
  EXPECT_NE(dynamic_cast<Gateway*>(gateway.get()), nullptr);
  EXPECT_EQ(node->loop(), 2);
}

TEST(ProtocolFactory, EachProtocolGetsItsMachines) {
  expect_machines<AlohaNode, RandomAccessGateway>("aloha");
  expect_machines<SlottedAlohaNode, RandomAccessGateway>("slotted_aloha");
  expect_machines<AdraNode, RandomAccessGateway>("adra");
  expect_machines<BeaconScheduleNode, BeaconScheduleGateway>("round_robin");
  expect_machines<BeaconScheduleNode, BeaconScheduleGateway>("mef");
  expect_machines<PollingNode, PollingGateway>("wifresh");
  expect_machines<PollingNode, PollingGateway>("pmef");
}

// Every registered protocol builds, for one loop and for many, with and without error models
// as it needs them: a registry entry the factory cannot build fails here.
TEST(ProtocolFactory, EveryRegisteredProtocolBuilds) {
  for (const ProtocolInfo& protocol : registered_protocols()) {
    for (const std::size_t loops : {std::size_t{1}, std::size_t{15}}) {
      SCOPED_TRACE(std::string(protocol.name) + " N=" + std::to_string(loops));
      const ProtocolFactory factory = factory_of(spec_of(std::string(protocol.name)), loops);
      EXPECT_EQ(&factory.protocol(), &protocol);
      ErrorModels models(loops);
      EXPECT_NE(factory.make_gateway(factory.needs_error_models() ? models.pointers
                                                                  : std::vector<const ErrorModel*>{}),
                nullptr);
      for (LoopId loop = 1; loop <= loops; ++loop) {
        EXPECT_EQ(factory.make_node(loop, RandomStream(1, StreamPurpose::mac_node, loop))->loop(), loop);
      }
    }
  }
}

TEST(ProtocolFactory, MetricPoliciesNeedErrorModels) {
  EXPECT_TRUE(factory_of(spec_of("pmef")).needs_error_models());
  EXPECT_TRUE(factory_of(spec_of("mef")).needs_error_models());
  ProtocolSpec by_age = spec_of("pmef");
  by_age.metric = RankingMetric::age;
  EXPECT_FALSE(factory_of(by_age).needs_error_models());
  EXPECT_FALSE(factory_of(spec_of("wifresh")).needs_error_models());
  EXPECT_FALSE(factory_of(spec_of("round_robin")).needs_error_models());
  EXPECT_THROW(factory_of(spec_of("pmef")).make_gateway({}), std::invalid_argument);
}

// Each scheduled protocol's gateway runs the registered policy its entry names
// (mac/policy_registry.hpp), with the spec's metric, and every gateway gets its own.
const SchedulingPolicy& policy_of(const GatewayMac& gateway) {
  if (const auto* beacon = dynamic_cast<const BeaconScheduleGateway*>(&gateway)) {
    return *beacon->config().policy;
  }
  return *dynamic_cast<const PollingGateway&>(gateway).config().policy;
}

TEST(ProtocolFactory, ScheduledGatewaysRunTheirRegisteredPolicy) {
  ErrorModels models(4);
  for (const ProtocolInfo& protocol : registered_protocols()) {
    if (!is_scheduled(protocol.mechanism)) continue;
    SCOPED_TRACE(std::string(protocol.name));
    ProtocolSpec spec = spec_of(std::string(protocol.name));
    spec.metric = RankingMetric::mse;
    const ProtocolFactory factory = factory_of(spec);
    const std::unique_ptr<GatewayMac> a = factory.make_gateway(models.pointers);
    const std::unique_ptr<GatewayMac> b = factory.make_gateway(models.pointers);
    EXPECT_EQ(policy_of(*a).name(), protocol.policy);
    EXPECT_EQ(policy_of(*a).ranking(), make_policy(protocol.policy, RankingMetric::mse)->ranking());
    EXPECT_NE(&policy_of(*a), &policy_of(*b));
  }
}

// protocol.policy puts any registered policy on a scheduled mechanism; unset, spec() names the
// protocol's own; a random-access protocol has none to replace.
TEST(ProtocolFactory, APolicyOfTheSpecReplacesTheProtocols) {
  ErrorModels models(4);
  for (const char* protocol : {"round_robin", "mef", "wifresh", "pmef"}) {
    for (const PolicyInfo& policy : registered_policies()) {
      SCOPED_TRACE(std::string(protocol) + " with " + std::string(policy.name));
      ProtocolSpec spec = spec_of(protocol);
      spec.policy = std::string(policy.name);
      const ProtocolFactory factory = factory_of(spec);
      EXPECT_EQ(factory.spec().policy, policy.name);
      EXPECT_EQ(policy_of(*factory.make_gateway(models.pointers)).name(), policy.name);
    }
  }
  EXPECT_EQ(factory_of(spec_of("pmef")).spec().policy, "pmef");
  EXPECT_EQ(factory_of(spec_of("round_robin")).spec().policy, "round_robin");
  EXPECT_FALSE(factory_of(spec_of("adra")).spec().policy.has_value());
  // max_age ranks by age alone: the gateway needs no error models then.
  ProtocolSpec by_age = spec_of("pmef");
  by_age.policy = "max_age";
  EXPECT_FALSE(factory_of(by_age).needs_error_models());
  EXPECT_NE(factory_of(by_age).make_gateway({}), nullptr);
}

TEST(ProtocolFactory, APolicyMustBeRegisteredAndOnAScheduledProtocol) {
  const auto message = [](const char* protocol, const char* policy) {
    ProtocolSpec spec = spec_of(protocol);
    spec.policy = policy;
    try {
      factory_of(spec);
    } catch (const ModelError& e) {
      EXPECT_EQ(e.field(), "protocol.policy");
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("pmef", "lottery"),
              ::testing::HasSubstr("protocol.policy: unknown scheduling policy \"lottery\"; "
                                   "allowed: round_robin, max_age"));
  EXPECT_THAT(message("slotted_aloha", "max_age"),
              ::testing::HasSubstr("protocol.policy: \"slotted_aloha\" is random access"));
}

// A policy outside the registry (what the Python module hands in): the factory makes a fresh
// one for each gateway of either scheduled mechanism, names it in spec(), and refuses it on
// random access.
class HighestIdPolicy final : public SchedulingPolicy {
 public:
  std::string_view name() const override { return "highest_id"; }
  LoopId select(TimeNs, std::uint64_t, std::span<const LoopView> loops) override {
    return loops.empty() ? no_loop : loops.back().loop;
  }
};

TEST(ProtocolFactory, ACustomPolicyReplacesTheRegisteredOne) {
  int made = 0;
  const PolicyMaker maker = [&made] {
    ++made;
    return std::make_unique<HighestIdPolicy>();
  };
  for (const char* protocol : {"round_robin", "pmef"}) {
    SCOPED_TRACE(protocol);
    ProtocolSpec spec = spec_of(protocol);
    spec.policy = "max_age";  // ignored
    const ProtocolFactory factory(spec, MacNetwork{4, 10 * kMillisecond}, maker);
    EXPECT_EQ(factory.spec().policy, "highest_id");
    EXPECT_FALSE(factory.needs_error_models());
    const int before = made;
    const std::unique_ptr<GatewayMac> a = factory.make_gateway({});
    const std::unique_ptr<GatewayMac> b = factory.make_gateway({});
    EXPECT_EQ(made, before + 2);
    EXPECT_EQ(policy_of(*a).name(), "highest_id");
    EXPECT_NE(&policy_of(*a), &policy_of(*b));
  }
  try {
    ProtocolFactory(spec_of("slotted_aloha"), MacNetwork{4, 10 * kMillisecond}, maker);
    ADD_FAILURE() << "a custom policy on slotted ALOHA was taken";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "protocol.policy");
  }
}

TEST(ProtocolFactory, NodesOutsideTheNetworkThrow) {
  const ProtocolFactory factory = factory_of(spec_of("round_robin"), 4);
  EXPECT_THROW(factory.make_node(0, RandomStream(1, StreamPurpose::mac_node, 0)), std::invalid_argument);
  EXPECT_THROW(factory.make_node(5, RandomStream(1, StreamPurpose::mac_node, 5)), std::invalid_argument);
}

// Impossible values throw when the factory is made, naming the scenario key.
TEST(ProtocolFactory, ImpossibleValuesThrowNamingTheKey) {
  const auto message = [](const ProtocolSpec& spec, std::size_t loops = 3) {
    try {
      factory_of(spec, loops);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  using ::testing::HasSubstr;
  EXPECT_THAT(message(spec_of("token_ring")),
              HasSubstr("protocol.name: unknown protocol \"token_ring\"; allowed: aloha, slotted_aloha"));
  EXPECT_THAT(message(spec_of("pmef"), 0), HasSubstr("network.loops: 0 loops; allowed: 1..4294967294"));
  ProtocolSpec sa = spec_of("slotted_aloha");
  sa.access_probability = 1.5;
  EXPECT_THAT(message(sa), HasSubstr("protocol.access_probability: 1.5 is not in [0, 1]"));
  sa.access_probability = -0.1;
  EXPECT_THAT(message(sa), HasSubstr("protocol.access_probability"));
  ProtocolSpec adra = spec_of("adra");
  adra.age_threshold = 0;
  EXPECT_THAT(message(adra), HasSubstr("protocol.age_threshold: 0 is below 1"));
  ProtocolSpec rr = spec_of("round_robin");
  rr.frame_length_slots = 0;
  EXPECT_THAT(message(rr), HasSubstr("protocol.frame_length_slots"));
  rr = spec_of("round_robin");
  rr.slot_duration = 1500;  // ns: not whole microseconds
  EXPECT_THAT(message(rr), HasSubstr("protocol.slot_ms"));
  ProtocolSpec polling = spec_of("pmef");
  polling.poll_timeout = 0;
  EXPECT_THAT(message(polling), HasSubstr("protocol.poll_timeout_ms"));
  polling = spec_of("pmef");
  polling.reliability_window = -1;
  EXPECT_THAT(message(polling), HasSubstr("protocol.reliability_window_ms"));
}

TEST(ProtocolFactory, SlottedAlohaDefaultsToOneOverN) {
  EXPECT_EQ(factory_of(spec_of("slotted_aloha"), 8).spec().access_probability, 0.125);
  EXPECT_EQ(factory_of(spec_of("slotted_aloha"), 1).spec().access_probability, 1.0);
  ProtocolSpec given = spec_of("slotted_aloha");
  given.access_probability = 0.3;
  EXPECT_EQ(factory_of(given, 8).spec().access_probability, 0.3);
  // Protocols without p leave it unset.
  EXPECT_FALSE(factory_of(spec_of("pmef"), 8).spec().access_probability.has_value());
}

TEST(ProtocolFactory, AdraDefaultsAreTheCappedOptimumWithTheNodeOffset) {
  for (const int n : {3, 5, 10}) {
    const theory::AdraOptimum optimum = theory::adra_optimum(n);
    const ProtocolSpec p = factory_of(spec_of("adra"), static_cast<std::size_t>(n)).spec();
    EXPECT_EQ(p.age_threshold, optimum.delta + 1);  // node δ = theory δ + 1
    EXPECT_EQ(p.access_probability, optimum.p);
    EXPECT_LE(optimum.delta, 3 * n / 2);
  }
}

TEST(ProtocolFactory, AdraWithTwoLoopsKeepsTheAccessProbabilityAtMostOneHalf) {
  // The formula's optimum for N = 2 is p = 1, which jams; the default keeps p ≤ 1 − 1/N and
  // is then the formula's best such point (checked on a grid here, independently).
  const ProtocolSpec p = factory_of(spec_of("adra"), 2).spec();
  EXPECT_LE(*p.access_probability, 0.5);
  EXPECT_GT(*p.access_probability, 0.0);
  const double chosen = theory::adra_mean_aoi(2, *p.age_threshold - 1, *p.access_probability);
  for (int delta = 1; delta <= 3; ++delta) {
    for (double q = 0.05; q <= 0.5; q += 0.05) {
      EXPECT_LE(chosen, theory::adra_mean_aoi(2, delta, q) + 1e-9) << delta << " " << q;
    }
  }
  EXPECT_LT(chosen, theory::slotted_aloha_mean_aoi(2, 0.5));
}

TEST(ProtocolFactory, AdraExplicitValuesStandAndAThresholdAloneGetsItsBestP) {
  ProtocolSpec spec = spec_of("adra");
  spec.age_threshold = 4;
  spec.access_probability = 0.25;
  const ProtocolSpec both = factory_of(spec, 5).spec();
  EXPECT_EQ(both.age_threshold, 4);
  EXPECT_EQ(both.access_probability, 0.25);
  const theory::AdraOptimum optimum = theory::adra_optimum(5);
  ProtocolSpec only_delta = spec_of("adra");
  only_delta.age_threshold = 4;
  const ProtocolSpec delta_decided = factory_of(only_delta, 5).spec();
  EXPECT_EQ(delta_decided.age_threshold, 4);
  // p: the best for that δ (theory δ = 3) on a grid of step 0.8 / 1000 in (0, 1 − 1/N].
  const double p_for_delta = *delta_decided.access_probability;
  EXPECT_GT(p_for_delta, 0.0);
  EXPECT_LE(p_for_delta, 0.8);
  for (const double other : {p_for_delta - 0.0008, p_for_delta + 0.0008, 0.1, 0.5, 0.8}) {
    if (other <= 0.0 || other > 0.8) continue;
    EXPECT_LE(theory::adra_mean_aoi(5, 3, p_for_delta), theory::adra_mean_aoi(5, 3, other)) << other;
  }
  ProtocolSpec only_p = spec_of("adra");
  only_p.access_probability = 0.25;
  const ProtocolSpec p_decided = factory_of(only_p, 5).spec();
  EXPECT_EQ(p_decided.age_threshold, optimum.delta + 1);
  EXPECT_EQ(p_decided.access_probability, 0.25);
}

TEST(RankingMetric, NamesRoundTrip) {
  for (const RankingMetric metric : {RankingMetric::nmse, RankingMetric::mse, RankingMetric::age,
                                     RankingMetric::control_cost}) {
    EXPECT_EQ(parse_ranking_metric(name(metric)), metric);
  }
  EXPECT_FALSE(parse_ranking_metric("cost").has_value());
  EXPECT_EQ(ranking_metric_names(), "\"nmse\", \"mse\", \"age\", \"control_cost\"");
}

}  // namespace
}  // namespace ncsmac::mac
