// The paper's qualitative results, on its own scenarios (experiments/paper/*.toml, lab
// preset, 20 repetitions of 30 s): section "Contention-Free Protocols' Performance" and
// "Contention-Based Protocols' Performance", and the headline claims listed in
// docs/paper-claims.md. An ordering A < B holds here only if the 99 %
// confidence intervals over repetitions do not overlap (mean_A + h_A < mean_B − h_B): the
// runs have fixed seeds, so the test is deterministic, and the CI separation says the
// ordering is not an accident of those seeds.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/sim/confidence_interval.hpp"
#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/experiment/repetitions.hpp"

namespace ncsmac {
namespace {

struct Kpis {
  sim::Estimate aoi, mse, lqg;
  std::size_t diverged = 0;  // repetitions the simulator flagged (docs/divergence.md)
};

Kpis run(const std::string& scenario, const std::vector<std::string>& overrides) {
  RunScenario s = load_run_scenario(std::string(NCSMAC_SOURCE_DIR) + "/experiments/paper/" + scenario,
                                    overrides);
  sim::attach_protocol(s.protocol, s.simulation);
  const auto runs = experiment::run_repetitions(s.simulation, s.repetitions);
  std::vector<double> aoi, mse, lqg;
  std::size_t diverged = 0;
  for (const sim::RunResult& r : runs) {
    aoi.push_back(r.network.mean_aoi);
    mse.push_back(r.network.mean_mse);
    lqg.push_back(r.network.mean_lqg_cost);
    diverged += r.diverged ? 1 : 0;
  }
  return {sim::estimate_mean(aoi), sim::estimate_mean(mse), sim::estimate_mean(lqg), diverged};
}

bool clearly_below(const sim::Estimate& a, const sim::Estimate& b) {
  return a.mean + a.half_width < b.mean - b.half_width;
}

std::string show(const sim::Estimate& e) {
  return std::to_string(e.mean) + " ± " + std::to_string(e.half_width);
}

class ContentionFreeAtN15 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const char* protocol : {"round_robin", "mef", "wifresh", "pmef"}) {
      (*results_)[protocol] =
          run("contention_free.toml", {std::string("protocol.name=") + protocol, "network.loops=15"});
    }
  }
  static const Kpis& of(const std::string& protocol) { return results_->at(protocol); }
  static inline auto* results_ = new std::map<std::string, Kpis>();
};

TEST_F(ContentionFreeAtN15, MefBeatsRoundRobinInMseAndLqgCost) {
  EXPECT_TRUE(clearly_below(of("mef").mse, of("round_robin").mse))
      << show(of("mef").mse) << " vs " << show(of("round_robin").mse);
  EXPECT_TRUE(clearly_below(of("mef").lqg, of("round_robin").lqg))
      << show(of("mef").lqg) << " vs " << show(of("round_robin").lqg);
}

TEST_F(ContentionFreeAtN15, PmefBeatsWiFreshInMseAndLqgCost) {
  EXPECT_TRUE(clearly_below(of("pmef").mse, of("wifresh").mse))
      << show(of("pmef").mse) << " vs " << show(of("wifresh").mse);
  EXPECT_TRUE(clearly_below(of("pmef").lqg, of("wifresh").lqg))
      << show(of("pmef").lqg) << " vs " << show(of("wifresh").lqg);
}

TEST_F(ContentionFreeAtN15, WiFreshHasTheLowestMeanAoi) {
  for (const char* other : {"round_robin", "mef", "pmef"}) {
    EXPECT_TRUE(clearly_below(of("wifresh").aoi, of(other).aoi))
        << show(of("wifresh").aoi) << " vs " << other << " " << show(of(other).aoi);
  }
}

TEST_F(ContentionFreeAtN15, MefsMeanAoiIsAboveRoundRobins) {
  // The paper: MEF's mean AoI exceeds 20 at N = 15 while RR's stays below 10. Here MEF's is
  // above RR's, which stays below 10 (near (N+1)/2 = 8).
  EXPECT_TRUE(clearly_below(of("round_robin").aoi, of("mef").aoi));
  EXPECT_LT(of("round_robin").aoi.mean, 10.0);
}

TEST(ContentionBased, SlottedAlohaLqgCostDivergesByN8) {
  // The paper: "already for N = 8, SA reaches an LQG cost up to 1e16". Diverging is the
  // simulator's flag (a state passed |x|^2 = 1e10, docs/divergence.md): nearly every
  // repetition at N = 8 (19 or 20 of 20), rarely one at N = 3, where a hard loop's long outage
  // now and then lets it pass the threshold: 1.25-3 % of repetitions (400 repetitions of seeds
  // 1 and 2: 11 and 7 with the plant noise of PCG64, 12 and 5 with NoiseStream's). Binomial
  // tails (scipy): more than 4 of 20 at p = 3 % and fewer than 15 of 20 at p = 95 % each have
  // probability below 4e-4. The mean LQG cost at N = 3 stays
  // well below what a loop diverged for good reaches (Q |x|^2 = 1e12 with Q = 100).
  const Kpis n3 = run("random_access.toml", {"protocol.name=slotted_aloha", "network.loops=3"});
  const Kpis n8 = run("random_access.toml", {"protocol.name=slotted_aloha", "network.loops=8"});
  EXPECT_GE(n8.diverged, 15u) << show(n8.lqg);
  EXPECT_LE(n3.diverged, 4u) << show(n3.lqg);
  EXPECT_LT(n3.lqg.mean, 1e10) << show(n3.lqg);
}

TEST(ContentionBased, AdraBeatsSlottedAlohaInMeanAoi) {
  for (const char* n : {"network.loops=5", "network.loops=8"}) {
    const Kpis sa = run("random_access.toml", {"protocol.name=slotted_aloha", n});
    const Kpis adra = run("random_access.toml", {"protocol.name=adra", n});
    EXPECT_TRUE(clearly_below(adra.aoi, sa.aoi)) << n << ": " << show(adra.aoi) << " vs " << show(sa.aoi);
  }
}

}  // namespace
}  // namespace ncsmac
