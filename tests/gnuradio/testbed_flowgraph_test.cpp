// `ncsmac testbed --radio gnuradio` hands the scenario's protocol to the MAC blocks as an option
// string (apps/ncsmac/testbed_flowgraph.hpp): the blocks' own parser (mac_block_config) must
// read it back as the same ProtocolSpec, for the defaults and for every field set otherwise.
// And the error of an ncsmac built without the module.
#include "testbed_flowgraph.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mac_block_config.hpp"

namespace ncsmac::cli {
namespace {

void expect_same(const mac::ProtocolSpec& a, const mac::ProtocolSpec& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.policy, b.policy);
  EXPECT_EQ(a.metric, b.metric);
  EXPECT_EQ(a.access_probability, b.access_probability);
  EXPECT_EQ(a.age_threshold, b.age_threshold);
  EXPECT_EQ(a.stagger_initial_ages, b.stagger_initial_ages);
  EXPECT_EQ(a.frame_length_slots, b.frame_length_slots);
  EXPECT_EQ(a.slot_duration, b.slot_duration);
  EXPECT_EQ(a.poll_timeout, b.poll_timeout);
  EXPECT_EQ(a.reliability_window, b.reliability_window);
  EXPECT_EQ(a.queue, b.queue);
}

TEST(TestbedFlowgraph, DefaultsReadBackAsTheSameSpec) {
  mac::ProtocolSpec spec;
  spec.name = "round_robin";
  const std::string options = protocol_block_options(spec);
  expect_same(radio::parse_protocol_spec(spec.name, options), spec);
}

TEST(TestbedFlowgraph, EveryFieldReadsBack) {
  mac::ProtocolSpec spec;
  spec.name = "adra";
  spec.policy = "max_age";
  spec.metric = mac::RankingMetric::mse;
  spec.access_probability = 0.125;
  spec.age_threshold = 7;
  spec.stagger_initial_ages = false;
  spec.frame_length_slots = 16;
  spec.slot_duration = 12'500'000;      // 12.5 ms: a fractional millisecond
  spec.poll_timeout = 7'250'000;
  spec.reliability_window = 250'000'000;
  spec.queue = mac::QueueDiscipline::fcfs;
  const std::string options = protocol_block_options(spec);
  expect_same(radio::parse_protocol_spec(spec.name, options), spec);
  EXPECT_NE(options.find("slot_ms=12.5"), std::string::npos) << options;
}

// This test program compiles testbed_flowgraph.cpp without the build's module paths, as an
// ncsmac built without the module is: asking for the flowgraph says what to install and build.
TEST(TestbedFlowgraph, WithoutTheModuleTheErrorSaysWhatToInstallAndBuild) {
  testbed::TestbedSetup setup;
  try {
    EXPECT_THROW(prepare_gnuradio_module(), std::runtime_error);
    (void)virtual_air_command(setup, 0, 30000, "127.0.0.1", "report.json");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("--radio gnuradio"), std::string::npos) << text;
    EXPECT_NE(text.find("without the GNU Radio module"), std::string::npos) << text;
    EXPECT_NE(text.find("gnuradio-dev"), std::string::npos) << text;
    EXPECT_NE(text.find("ncsmac_python"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace ncsmac::cli
