// The KPIs of one simulation run (paper section "Experimental Results": mean AoI, MSE, LQG
// cost over the evaluation window) plus what a network engineer asks for.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac::sim {

// One loop: its KPIs' means (KpiMeans: mean_aoi, ..., max_aoi) and its frames.
struct LoopResult : KpiMeans {
  std::string class_name;
  // Over the whole run: data frames the node sent, updates the GW received from it, and why
  // the others were lost at the GW.
  std::uint64_t transmissions = 0;
  std::uint64_t deliveries = 0;
  std::uint64_t collisions = 0;
  std::uint64_t link_losses = 0;
  std::uint64_t half_duplex_losses = 0;
  double delivery_share = 0;  // this loop's deliveries / all deliveries
};

struct TraceRow {
  std::uint16_t loop = 0;
  Step step = 0;
  Step age = 0;
  std::vector<double> state, estimate, input;
};

struct RunResult {
  std::uint64_t repetition = 0;
  std::vector<LoopResult> loops;
  KpiMeans network;
  std::uint64_t transmissions = 0;  // every frame on the air, GW's included
  std::uint64_t deliveries = 0;
  std::uint64_t collisions = 0;
  // The GW's poll counters (mac::MacStats): round trips answered in time, measured from the
  // GW's poll to the answer's end at the GW, in ms (0 without round trips); polls that timed
  // out, and answers that came after their poll's timeout. All 0 without polling.
  std::uint64_t poll_round_trips = 0;
  double mean_poll_round_trip_ms = 0;
  double max_poll_round_trip_ms = 0;
  std::uint64_t poll_timeouts = 0;
  std::uint64_t late_poll_answers = 0;
  bool diverged = false;
  std::string divergence;  // which loop and step, when diverged
  Step steps_simulated = 0;
  std::vector<TraceRow> trace;
};

}  // namespace ncsmac::sim
