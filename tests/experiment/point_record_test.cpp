// What the store keeps about a point: its classes' MSE/nMSE tables and the closed forms of
// its protocol, checked against the theory functions and the paper's eq. mse directly.
#include "ncsmac/experiment/point_record.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "ncsmac/theory/aoi_formulas.hpp"
#include "scenario/scenario_test_support.hpp"

namespace ncsmac::experiment {
namespace {

constexpr const char* kScenario = R"(
[loop_class.easy]
builtin = "easy"
[loop_class.hard]
builtin = "hard"
[loop_class.pendulum]
builtin = "pendulum"
[network]
classes = ["easy", "hard", "pendulum"]
loops = 6
[protocol]
name = "slotted_aloha"
)";

store::PointRecord record_for(const std::vector<std::string>& overrides) {
  const std::string file = ncsmac::testing::write_temp_toml(kScenario);
  SweepPoint point;
  point.index = 3;
  point.label = "protocol.name=x";
  point.parameters = {{"protocol.name", "\"x\"", "x"}};
  return point_record(point, load_run_scenario(file, overrides));
}

double theory_value(const store::PointRecord& r, const std::string& quantity) {
  for (const auto& [name, value] : r.theory) {
    if (name == quantity) return value;
  }
  ADD_FAILURE() << "no " << quantity;
  return NAN;
}

TEST(PointRecord, ClassesCarryTheirMseTables) {
  const store::PointRecord r = record_for({});
  EXPECT_EQ(r.point_id, 3u);
  EXPECT_EQ(r.parameters[0].second, "x");  // the label, not the TOML text
  EXPECT_EQ(r.loops, 6u);
  EXPECT_EQ(r.preset, "lab");
  ASSERT_EQ(r.classes.size(), 3u);
  const store::LoopClassRecord& hard = r.classes[1];
  EXPECT_EQ(hard.name, "hard");
  ASSERT_EQ(hard.mse.size(), static_cast<std::size_t>(kErrorModelAges));
  // Scalar, Σ = 1: MSE(Δ) = Σ_{d<Δ} A^{2d} (paper eq. covariance_error), A = 1.2 for hard.
  double sum = 0;
  for (int d = 0; d < 8; ++d) sum += std::pow(1.2, 2 * d);
  EXPECT_NEAR(hard.mse[7], sum, 1e-9 * sum);
  EXPECT_EQ(r.classes[2].state_dimension, 4u);
  EXPECT_DOUBLE_EQ(r.classes[2].nmse[0], 1.0);  // nMSE(1) = tr Σ / tr Σ
}

TEST(PointRecord, TheoryIsTheProtocolsFormulaAtItsParameters) {
  const store::PointRecord sa = record_for({});
  EXPECT_DOUBLE_EQ(theory_value(sa, "mean_aoi"), theory::slotted_aloha_mean_aoi(6, 1.0 / 6));
  EXPECT_DOUBLE_EQ(theory_value(sa, "sa_optimal_mean_aoi"), theory::slotted_aloha_mean_aoi(6, 1.0 / 6));
  const store::PointRecord adra = record_for({"protocol.name=adra", "protocol.age_threshold=5"});
  const double p = theory_value(adra, "access_probability");
  EXPECT_EQ(theory_value(adra, "age_threshold_theory"), 4);
  EXPECT_DOUBLE_EQ(theory_value(adra, "mean_aoi"), theory::adra_mean_aoi(6, 4, p));
  const store::PointRecord rr = record_for({"protocol.name=round_robin"});
  EXPECT_DOUBLE_EQ(theory_value(rr, "mean_aoi"), 3.5);
}

}  // namespace
}  // namespace ncsmac::experiment
