#include "mac_block_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ncsmac::radio {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& protocol, const std::string& options) {
  try {
    (void)parse_protocol_spec(protocol, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MacBlockConfig, OptionsSetTheScenarioKeys) {
  const mac::ProtocolSpec spec = parse_protocol_spec(
      "pmef", "metric=mse, slot_ms=5 poll_timeout_ms=7.5 queue=fcfs reliability_window_ms=250");
  EXPECT_EQ(spec.name, "pmef");
  EXPECT_EQ(spec.metric, mac::RankingMetric::mse);
  EXPECT_EQ(spec.slot_duration, 5 * kMillisecond);
  EXPECT_EQ(spec.poll_timeout, 7'500'000);
  EXPECT_EQ(spec.queue, mac::QueueDiscipline::fcfs);
  EXPECT_EQ(spec.reliability_window, 250 * kMillisecond);

  const mac::ProtocolSpec adra = parse_protocol_spec(
      "adra", "access_probability=0.25 age_threshold=7 stagger_initial_ages=false");
  EXPECT_EQ(adra.access_probability, 0.25);
  EXPECT_EQ(adra.age_threshold, 7);
  EXPECT_FALSE(adra.stagger_initial_ages);

  const mac::ProtocolSpec rr =
      parse_protocol_spec("round_robin", "frame_length_slots=8 policy=max_age");
  EXPECT_EQ(rr.frame_length_slots, 8);
  EXPECT_EQ(rr.policy, "max_age");
  EXPECT_EQ(parse_protocol_spec("round_robin", "").frame_length_slots,
            mac::ProtocolSpec{}.frame_length_slots);
}

TEST(MacBlockConfig, BadOptionsNameTheParameterTheKeyAndWhatIsAllowed) {
  EXPECT_THAT(error_of("csma", ""), HasSubstr("protocol: unknown protocol \"csma\"; allowed:"));
  EXPECT_THAT(error_of("pmef", "slot=10"),
              HasSubstr("options: slot=10: unknown key; allowed: policy"));
  EXPECT_THAT(error_of("pmef", "slot_ms"), HasSubstr("options: \"slot_ms\" is not key=value"));
  EXPECT_THAT(error_of("pmef", "slot_ms=ten"),
              HasSubstr("options: slot_ms=ten: must be a finite number"));
  EXPECT_THAT(error_of("pmef", "metric=aoi"), HasSubstr("metric=aoi: must be nmse, mse or age"));
  EXPECT_THAT(error_of("pmef", "queue=lifo"), HasSubstr("must be lcfs or fcfs"));
  EXPECT_THAT(error_of("adra", "age_threshold=0"), HasSubstr("must be 1..100000"));
  EXPECT_THAT(error_of("round_robin", "frame_length_slots=2000"), HasSubstr("must be 1..1024"));
  EXPECT_THAT(error_of("adra", "stagger_initial_ages=1"), HasSubstr("must be true or false"));
}

TEST(MacBlockConfig, TheFactoryDecidesDefaultsAndChecksRanges) {
  const MacBlockConfig sa = make_mac_block_config("slotted_aloha", "", 4, 10.0, 7, 2);
  ASSERT_TRUE(sa.protocol.access_probability.has_value());
  EXPECT_DOUBLE_EQ(*sa.protocol.access_probability, 0.25);  // SA's default p = 1/N
  EXPECT_EQ(sa.network.loop_count, 4U);
  EXPECT_EQ(sa.network.sample_period, 10 * kMillisecond);
  EXPECT_EQ(sa.seed, 7U);
  EXPECT_EQ(sa.repetition, 2U);

  EXPECT_THROW(
      (void)make_mac_block_config("slotted_aloha", "access_probability=1.5", 4, 10.0, 1, 0),
      std::invalid_argument);
  EXPECT_THROW((void)make_mac_block_config("pmef", "", 0, 10.0, 1, 0), std::invalid_argument);
  EXPECT_THROW((void)make_mac_block_config("pmef", "", 4, 0.0, 1, 0), std::invalid_argument);
}

TEST(MacBlockConfig, LoopClassesGiveOneErrorModelPerLoop) {
  EXPECT_EQ(error_models_of({"easy"}, 3).size(), 3U);
  EXPECT_EQ(error_models_of({"easy", "mid", "hard"}, 3).size(), 3U);
  EXPECT_THROW((void)error_models_of({"easy", "mid"}, 3), std::invalid_argument);
  try {
    (void)error_models_of({"easy", "medium"}, 2);
    FAIL() << "an unknown class must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("loop_classes: loop 2:"));
  }
}

}  // namespace
}  // namespace ncsmac::radio
