// Bit-identity guard for the simulator engine: a 64-bit FNV-1a digest of every field of
// RunResult (doubles by their bit patterns, strings, the full trace) for all seven protocols,
// N = 3, 15 and 100, scalar / pendulum / mixed loops, the lab and ideal presets, compared with
// recorded digests (simulator_digests.inc). A change to the
// engine that alters any result — one bit of one KPI, one trace row, the order of tied
// events — changes a digest.
//
// To re-record after an intended change of results (not an engine optimisation):
//   NCSMAC_PRINT_DIGESTS=1 build/release/tests/sim/sim_tests --gtest_filter='SimulatorDigest.*'
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "ncsmac/experiment/repetitions.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::all_protocols;
using testing::make_config;
using testing::spec_of;

class Digest {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ull;
    }
  }
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void str(const std::string& s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  void doubles(const std::vector<double>& v) {
    u64(v.size());
    for (const double x : v) f64(x);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

std::uint64_t digest_of(const RunResult& r) {
  Digest d;
  d.u64(r.repetition);
  d.u64(r.loops.size());
  for (const LoopResult& l : r.loops) {
    d.str(l.class_name);
    d.f64(l.mean_aoi);
    d.f64(l.mean_mse);
    d.f64(l.mean_nmse);
    d.f64(l.mean_estimation_error_sq);
    d.f64(l.mean_lqg_cost);
    d.i64(l.max_aoi);
    d.u64(l.transmissions);
    d.u64(l.deliveries);
    d.u64(l.collisions);
    d.u64(l.link_losses);
    d.u64(l.half_duplex_losses);
    d.f64(l.delivery_share);
  }
  d.f64(r.network.mean_aoi);
  d.f64(r.network.mean_mse);
  d.f64(r.network.mean_nmse);
  d.f64(r.network.mean_estimation_error_sq);
  d.f64(r.network.mean_lqg_cost);
  d.i64(r.network.max_aoi);
  d.u64(r.transmissions);
  d.u64(r.deliveries);
  d.u64(r.collisions);
  d.u64(r.poll_round_trips);
  d.f64(r.mean_poll_round_trip_ms);
  d.f64(r.max_poll_round_trip_ms);
  d.u64(r.poll_timeouts);
  d.u64(r.late_poll_answers);
  d.u64(r.diverged ? 1 : 0);
  d.str(r.divergence);
  d.i64(r.steps_simulated);
  d.u64(r.trace.size());
  for (const TraceRow& row : r.trace) {
    d.u64(row.loop);
    d.i64(row.step);
    d.i64(row.age);
    d.doubles(row.state);
    d.doubles(row.estimate);
    d.doubles(row.input);
  }
  return d.value();
}

struct Case {
  std::string protocol;
  std::size_t n;
  std::string preset;
  std::string loops;  // scalar, pendulum, mixed

  std::string name() const {
    return std::string(protocol) + "/" + std::to_string(n) + "/" + preset + "/" + loops;
  }
};

std::vector<std::string> classes_of(const std::string& loops) {
  if (loops == "scalar") return {"easy", "mid", "hard"};
  if (loops == "pendulum") return {"pendulum"};
  return {"pendulum", "easy", "mid", "hard"};
}

SimulationConfig config_of(const Case& c) {
  SimulationConfig config = make_config(c.n, spec_of(c.protocol), c.preset, classes_of(c.loops));
  // Shorter runs for larger N keep the test quick; ALOHA costs O(N) per loop-step.
  const Step steps = c.n <= 3 ? 3000 : c.n <= 15 ? 1000 : 200;
  config.step_count = steps;
  config.window = EvaluationWindow{steps / 6, steps * 5 / 6 - 1};
  config.traced_loops = {1, 2, 3};
  return config;
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const std::string& protocol : all_protocols()) {
    for (const std::size_t n : {std::size_t{3}, std::size_t{15}, std::size_t{100}}) {
      for (const char* preset : {"lab", "ideal"}) {
        for (const char* loops : {"scalar", "pendulum", "mixed"}) {
          cases.push_back(Case{protocol, n, preset, loops});
        }
      }
    }
  }
  return cases;
}

// Repetition 1 of each case, recorded as simulator_digests.inc says.
const std::map<std::string, std::uint64_t>& expected_digests() {
  static const std::map<std::string, std::uint64_t> digests = {
#include "sim/simulator_digests.inc"
  };
  return digests;
}

bool printing() {
  return std::getenv("NCSMAC_PRINT_DIGESTS") != nullptr;
}

TEST(SimulatorDigest, EveryProtocolSizePresetAndLoopMixIsBitIdentical) {
  const auto& expected = expected_digests();
  for (const Case& c : all_cases()) {
    const RunResult result = simulate(config_of(c), 1);
    const std::uint64_t digest = digest_of(result);
    if (printing()) {
      std::printf("    {\"%s\", 0x%016llxull},\n", c.name().c_str(),
                  static_cast<unsigned long long>(digest));
      continue;
    }
    const auto it = expected.find(c.name());
    ASSERT_NE(it, expected.end()) << c.name() << ": no recorded digest";
    EXPECT_EQ(digest, it->second) << c.name();
  }
  if (!printing()) {
    EXPECT_EQ(expected.size(), all_cases().size());
  }
}

// The same repetitions at 1, 2 and 3 threads, each equal to its single run.
TEST(SimulatorDigest, RepetitionsAreBitIdenticalAtAnyThreadCount) {
  for (const char* protocol : {"aloha", "round_robin", "pmef"}) {
    SCOPED_TRACE(std::string(protocol));
    const SimulationConfig config = config_of(Case{protocol, 15, "lab", "mixed"});
    std::vector<std::uint64_t> single;
    for (std::uint64_t r = 0; r < 4; ++r) single.push_back(digest_of(simulate(config, r)));
    for (const std::size_t threads : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
      const std::vector<RunResult> runs = experiment::run_repetitions(config, 4, threads);
      ASSERT_EQ(runs.size(), single.size());
      for (std::size_t r = 0; r < runs.size(); ++r) {
        EXPECT_EQ(digest_of(runs[r]), single[r]) << "threads " << threads << ", repetition " << r;
      }
    }
  }
}

}  // namespace
}  // namespace ncsmac::sim
