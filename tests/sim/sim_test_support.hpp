// Shared helpers of the sim and contract tests: a SimulationConfig from loop classes, a preset
// and a protocol, and a field-by-field comparison of RunResults.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "ncsmac/control/loop_catalogue.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/sim/presets.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac::sim::testing {

inline constexpr DurationNs kSlot = 10 * kMillisecond;

inline LoopSetup loop_of(const std::string& class_name) {
  LoopClass c = builtin_loop_class(class_name);
  LqrDesign design = design_lqr(c.system);
  return LoopSetup{class_name, c.system, design, std::nullopt};
}

// `n` loops cycling through `classes`, the named preset for 10 ms slots, the protocol attached.
inline SimulationConfig make_config(std::size_t n, const mac::ProtocolSpec& spec,
                                    const std::string& preset = "ideal",
                                    const std::vector<std::string>& classes = {"easy"}) {
  SimulationConfig config;
  for (std::size_t i = 0; i < n; ++i) config.loops.push_back(loop_of(classes[i % classes.size()]));
  config.sample_period = kSlot;
  EXPECT_TRUE(apply_preset(preset, spec, config));
  attach_protocol(spec, config);
  return config;
}

inline mac::ProtocolSpec spec_of(std::string_view name) {
  mac::ProtocolSpec spec;
  spec.name = std::string(name);
  return spec;
}

// Every registered protocol's name (mac/protocol_registry.hpp).
inline std::vector<std::string> all_protocols() {
  std::vector<std::string> names;
  for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
    names.emplace_back(protocol.name);
  }
  return names;
}

// Bit-identical (doubles compared with ==; NaN would make a run differ from itself, and no
// KPI is NaN in these runs).
inline void expect_identical(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.repetition, b.repetition);
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t i = 0; i < a.loops.size(); ++i) {
    SCOPED_TRACE("loop " + std::to_string(i + 1));
    const LoopResult& x = a.loops[i];
    const LoopResult& y = b.loops[i];
    EXPECT_EQ(x.class_name, y.class_name);
    EXPECT_EQ(x.mean_aoi, y.mean_aoi);
    EXPECT_EQ(x.mean_mse, y.mean_mse);
    EXPECT_EQ(x.mean_nmse, y.mean_nmse);
    EXPECT_EQ(x.mean_estimation_error_sq, y.mean_estimation_error_sq);
    EXPECT_EQ(x.mean_lqg_cost, y.mean_lqg_cost);
    EXPECT_EQ(x.max_aoi, y.max_aoi);
    EXPECT_EQ(x.transmissions, y.transmissions);
    EXPECT_EQ(x.deliveries, y.deliveries);
    EXPECT_EQ(x.collisions, y.collisions);
    EXPECT_EQ(x.link_losses, y.link_losses);
    EXPECT_EQ(x.half_duplex_losses, y.half_duplex_losses);
    EXPECT_EQ(x.delivery_share, y.delivery_share);
  }
  EXPECT_EQ(a.network.mean_aoi, b.network.mean_aoi);
  EXPECT_EQ(a.network.mean_mse, b.network.mean_mse);
  EXPECT_EQ(a.network.mean_nmse, b.network.mean_nmse);
  EXPECT_EQ(a.network.mean_estimation_error_sq, b.network.mean_estimation_error_sq);
  EXPECT_EQ(a.network.mean_lqg_cost, b.network.mean_lqg_cost);
  EXPECT_EQ(a.network.max_aoi, b.network.max_aoi);
  EXPECT_EQ(a.transmissions, b.transmissions);
  EXPECT_EQ(a.deliveries, b.deliveries);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.poll_round_trips, b.poll_round_trips);
  EXPECT_EQ(a.mean_poll_round_trip_ms, b.mean_poll_round_trip_ms);
  EXPECT_EQ(a.max_poll_round_trip_ms, b.max_poll_round_trip_ms);
  EXPECT_EQ(a.poll_timeouts, b.poll_timeouts);
  EXPECT_EQ(a.late_poll_answers, b.late_poll_answers);
  EXPECT_EQ(a.diverged, b.diverged);
  EXPECT_EQ(a.divergence, b.divergence);
  EXPECT_EQ(a.steps_simulated, b.steps_simulated);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].loop, b.trace[i].loop);
    EXPECT_EQ(a.trace[i].step, b.trace[i].step);
    EXPECT_EQ(a.trace[i].age, b.trace[i].age);
    EXPECT_EQ(a.trace[i].state, b.trace[i].state);
    EXPECT_EQ(a.trace[i].estimate, b.trace[i].estimate);
    EXPECT_EQ(a.trace[i].input, b.trace[i].input);
  }
}

// The scheduled protocols and, on the beacon schedule, the policies beyond the paper: what the
// batched ideal engine and the MAC-pass engine take.
inline std::vector<mac::ProtocolSpec> scheduled_specs() {
  std::vector<mac::ProtocolSpec> specs;
  for (const char* name : {"round_robin", "mef", "wifresh", "pmef"}) specs.push_back(spec_of(name));
  for (const char* policy : {"max_age", "whittle", "max_weight"}) {
    mac::ProtocolSpec spec = spec_of("mef");
    spec.policy = policy;
    specs.push_back(spec);
  }
  return specs;
}

// The paper's three classes repeating, `steps` steps up to N = 15 and 300 beyond (3 s), the
// paper's window scaled to the run.
inline SimulationConfig three_class_config(const mac::ProtocolSpec& spec, std::size_t n,
                                           const std::string& preset, std::uint64_t seed,
                                           Step steps) {
  SimulationConfig config = make_config(n, spec, preset, {"easy", "mid", "hard"});
  config.seed = seed;
  config.step_count = n <= 15 ? steps : 300;
  config.window = EvaluationWindow{config.step_count / 6, config.step_count * 5 / 6 - 1};
  return config;
}

// Standard error of the mean of `values` (sample standard deviation / √n).
inline double standard_error(const std::vector<double>& values) {
  double mean = 0;
  for (const double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double squares = 0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  const auto n = static_cast<double>(values.size());
  return std::sqrt(squares / (n - 1.0) / n);
}

}  // namespace ncsmac::sim::testing
