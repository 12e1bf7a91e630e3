// A scenario file for `ncsmac run`: the loop classes of scenario_file.hpp plus
//
//   [network]   classes = ["easy", "mid", "hard"]  the repeating order of classes over loops
//               loops = 15                          N (default: one loop per listed class)
//   [network.loop.K]  class, rx_power_dbm, loss_probability: loop K's own class or uplink
//   [protocol]  name = a registered protocol (`ncsmac protocols`): "aloha" | "slotted_aloha" |
//                      "adra" | "round_robin" | "mef" | "wifresh" | "pmef"
//               policy = a registered scheduling policy in place of the protocol's own
//                        (scheduled protocols only): "round_robin" | "max_age" | "mef" |
//                        "wifresh" | "pmef"
//               metric = "nmse" | "mse" | "age"     (policies that rank by it; default nmse)
//               access_probability, age_threshold, stagger_initial_ages (slotted_aloha, adra)
//               frame_length_slots = 20, slot_ms = 10, poll_timeout_ms = 12,
//               reliability_window_ms = 500, queue = "lcfs" | "fcfs"
//   [timing]    sample_period_ms = 10, phases = "random" | "aligned",
//               processing_delay_ms, processing_jitter_ms
//   [medium]    preset = "lab" | "ideal" | "gmsk" (docs/calibration.md), then any of
//               bit_rate_bps, preamble_us, turnaround_us, capture, capture_threshold_db,
//               capture_window_us, loss_probability,
//               rx_power_dbm, rx_power_spread_db, data_airtime_ms, control_airtime_ms,
//               gilbert_elliott = { mean_good_s, mean_bad_s, loss_good, loss_bad }
//   [run]       duration_s = 30, evaluation_first_step = 501, evaluation_last_step = 2500,
//               repetitions = 20, seed = 1, threads = 0 (all cores), trace_loops = [],
//               trace_first_step, trace_last_step (the steps of the traces a store keeps)
//   [sweep]     axes of values to run (scenario/sweep.hpp)
//
// `overrides` are "dotted.key=value" strings (the CLI's --set), applied to the file's TOML
// before it is read, with the value parsed as TOML (a bare word counts as a string).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ncsmac/scenario/scenario_file.hpp"
#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/sim/simulation_config.hpp"

namespace ncsmac {

struct RunScenario {
  ScenarioFile file;
  std::vector<std::string> loop_classes;  // class of loop i + 1
  mac::ProtocolSpec protocol;
  // Everything but the MAC factories (sim/attach_protocol.hpp adds them).
  sim::SimulationConfig simulation;
  std::string medium_preset;
  // Loop K's uplink settings, applied to the medium's default link of loop K: its link class
  // ([network] links = [...] cycled over the loops, each a [network.link.NAME]), then its own
  // [network.loop.K] keys over them. A Gilbert–Elliott model, when set, replaces
  // loss_probability (docs/medium.md).
  struct LoopOverride {
    std::size_t loop = 0;  // 1-based
    std::optional<double> rx_power_dbm;
    std::optional<double> loss_probability;
    std::optional<medium::GilbertElliott> gilbert_elliott;
  };
  std::vector<LoopOverride> link_overrides;
  std::size_t repetitions = 20;
  std::size_t threads = 0;
  // The steps of the traces worth storing (all by default).
  struct {
    Step first = 0;
    Step last = 0;
  } trace_steps;
};

// Throws ConfigError naming the file (or "--set") and the key.
RunScenario load_run_scenario(const std::string& file, const std::vector<std::string>& overrides = {});
// The same for the file's text (as a result store keeps it); `file` names it in errors.
RunScenario load_run_scenario_text(const std::string& text, const std::string& file,
                                   const std::vector<std::string>& overrides = {});

}  // namespace ncsmac
