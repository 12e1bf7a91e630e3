// estimate_mean: the mean and the two-sided Student-t interval, by hand.
#include "ncsmac/sim/confidence_interval.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ncsmac::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// t quantiles for df = 4 (tables): 0.995 → 4.604094871, 0.975 → 2.776445105.
constexpr double kT995Df4 = 4.604094871;
constexpr double kT975Df4 = 2.776445105;

TEST(EstimateMean, MeanAndTIntervalOfFiveValues) {
  const std::vector<double> values = {1, 2, 3, 4, 5};
  const Estimate e = estimate_mean(values);
  EXPECT_EQ(e.count, 5u);
  EXPECT_DOUBLE_EQ(e.mean, 3.0);
  // s² = (4 + 1 + 0 + 1 + 4) / 4 = 2.5; SE = √(2.5 / 5) = √0.5.
  EXPECT_NEAR(e.half_width, kT995Df4 * std::sqrt(0.5), 1e-8);
  EXPECT_NEAR(estimate_mean(values, 0.95).half_width, kT975Df4 * std::sqrt(0.5), 1e-8);
}

TEST(EstimateMean, NaNValuesAreSkipped) {
  const std::vector<double> values = {kNaN, 1, 2, kNaN, 3, 4, 5};
  const Estimate e = estimate_mean(values);
  EXPECT_EQ(e.count, 5u);
  EXPECT_DOUBLE_EQ(e.mean, 3.0);
  EXPECT_NEAR(e.half_width, kT995Df4 * std::sqrt(0.5), 1e-8);
}

TEST(EstimateMean, InfinityPropagates) {
  const std::vector<double> values = {1, 2, kInf, 4};
  const Estimate e = estimate_mean(values);
  EXPECT_EQ(e.mean, kInf);
  EXPECT_EQ(e.count, 4u);
  EXPECT_EQ(e.half_width, 0.0);
}

TEST(EstimateMean, SingleAndEmpty) {
  const std::vector<double> one = {7.5};
  const Estimate single = estimate_mean(one);
  EXPECT_EQ(single.mean, 7.5);
  EXPECT_EQ(single.half_width, 0.0);
  EXPECT_EQ(single.count, 1u);
  const Estimate empty = estimate_mean(std::vector<double>{});
  EXPECT_TRUE(std::isnan(empty.mean));
  EXPECT_EQ(empty.count, 0u);
  const std::vector<double> only_nan = {kNaN, kNaN};
  EXPECT_TRUE(std::isnan(estimate_mean(only_nan).mean));
}

TEST(EstimateMean, EqualValuesHaveZeroWidth) {
  const std::vector<double> values = {2.5, 2.5, 2.5};
  const Estimate e = estimate_mean(values);
  EXPECT_EQ(e.mean, 2.5);
  EXPECT_EQ(e.half_width, 0.0);
}

}  // namespace
}  // namespace ncsmac::sim
