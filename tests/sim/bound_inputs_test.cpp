// bound_inputs against the simulator: on the ideal preset (one attempt per slot, no loss) no
// scheduler's simulated mean MSE goes below theory::scheduling_lower_bound of the same
// network, and the paper's pMEF comes within a few percent of it at N = 15.
#include "ncsmac/sim/bound_inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::make_config;
using testing::spec_of;

TEST(BoundInputs, TablesAreEachLoopsMetricAndLinkSuccess) {
  SimulationConfig config = make_config(3, spec_of("round_robin"), "ideal", {"easy", "hard"});
  medium::LinkModel lossy;
  lossy.loss_probability = 0.25;
  config.loops[1].uplink = lossy;
  medium::LinkModel bursty;
  bursty.gilbert_elliott = medium::GilbertElliott{1.0, 0.1, 0.05, 0.9};
  config.loops[2].uplink = bursty;
  const auto loops = bound_loops(config, BoundMetric::mse, 40);
  ASSERT_EQ(loops.size(), 3u);
  EXPECT_EQ(loops[0].success_probability, 1.0);
  EXPECT_EQ(loops[1].success_probability, 0.75);
  EXPECT_EQ(loops[2].success_probability, 0.95);  // the better state's
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const ErrorModel errors(config.loops[i].system.A(), config.loops[i].system.sigma());
    ASSERT_EQ(loops[i].metric_by_age.size(), 40u);
    EXPECT_EQ(loops[i].metric_by_age[0], errors.mse(1));
    EXPECT_EQ(loops[i].metric_by_age[39], errors.mse(40));
  }
  const auto nmse = bound_loops(config, BoundMetric::nmse, 5);
  const ErrorModel hard(config.loops[1].system.A(), config.loops[1].system.sigma());
  EXPECT_EQ(nmse[1].metric_by_age[4], hard.nmse(5));
  // A diverging metric's table stops before it overflows.
  const auto long_tables = bound_loops(config, BoundMetric::mse, 5000);
  EXPECT_LT(long_tables[1].metric_by_age.size(), 5000u);
  EXPECT_TRUE(std::isfinite(long_tables[1].metric_by_age.back()));
  EXPECT_THROW(bound_loops(config, BoundMetric::mse, 0), std::invalid_argument);
}

// The paper's loop classes (easy, mid, hard in turn), ideal preset, one repetition of 30 s:
// every scheduled protocol's mean MSE over steps 501..2500 is at least the bound (up to 0.5 %:
// the window is a finite average of a schedule that is periodic, or nearly, and may end part
// way through a period, which moves the mean by at most the period's share of the window),
// and pMEF is within 5 % of it (measured 3.4 % at N = 15).
TEST(BoundInputs, NoSimulatedSchedulerBeatsTheBound) {
  for (const std::size_t n : {std::size_t{3}, std::size_t{8}, std::size_t{15}}) {
    const SimulationConfig network = make_config(n, spec_of("round_robin"), "ideal",
                                                 {"easy", "mid", "hard"});
    const double bound = theory::scheduling_lower_bound(bound_loops(network, BoundMetric::mse,
                                                                    10'000))
                             .value;
    for (const char* protocol : {"round_robin", "mef", "wifresh", "pmef"}) {
      const SimulationConfig config = make_config(n, spec_of(protocol), "ideal",
                                                  {"easy", "mid", "hard"});
      const double mse = simulate(config, 1).network.mean_mse;
      std::printf("N=%zu %s: mean MSE %.4f, bound %.4f, ratio %.4f\n", n, protocol, mse, bound,
                  mse / bound);
      EXPECT_GE(mse, bound * 0.995) << protocol << ", N = " << n;
      if (std::string(protocol) == "pmef") {
        EXPECT_LE(mse, bound * 1.05) << "N = " << n;
      }
    }
  }
}

}  // namespace
}  // namespace ncsmac::sim
