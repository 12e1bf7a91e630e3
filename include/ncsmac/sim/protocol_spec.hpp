// Which MAC protocol a run uses and its parameters (paper section "MAC Protocols"), as read
// from a scenario file; sim/protocol_factory.hpp builds the node and gateway machines from it.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "ncsmac/core/time.hpp"

namespace ncsmac::sim {

enum class ProtocolName {
  aloha,          // pure ALOHA: send each sample at once
  slotted_aloha,  // SA: send with probability p at each slot start
  adra,           // age-dependent random access: SA gated by an age threshold δ
  round_robin,    // beacon schedule, loops in id order (eq. roundrobin)
  mef,            // beacon schedule, greedy max error first (eq. mef)
  wifresh,        // polling, argmax r·Δ̃ (eq. wifresh)
  pmef,           // polling, argmax r·nMSE(Δ̃) (eq. polmef with eq. normalizedMSE)
};

// What MEF and pMEF rank by: nMSE (the paper's proposal, default), raw MSE, or AoI.
enum class ErrorMetric { nmse, mse, age };

enum class Queueing { lcfs, fcfs };

struct ProtocolSpec {
  ProtocolName name = ProtocolName::pmef;
  ErrorMetric metric = ErrorMetric::nmse;
  // SA and ADRA: access probability p (default: SA 1/N, ADRA the constrained optimum).
  std::optional<double> access_probability;
  // ADRA: age threshold δ in sampling periods (default: the constrained optimum).
  std::optional<int> age_threshold;
  // ADRA: stagger the nodes' starting ages over [0, δ) so they do not all reach δ together.
  bool stagger_initial_ages = true;
  // Slotted mechanisms (SA, ADRA, RR, MEF): a beacon every frame_length_slots slots.
  std::uint16_t frame_length_slots = 20;
  DurationNs slot_duration = 10 * kMillisecond;
  // Polling mechanisms (WiFresh, pMEF).
  DurationNs poll_timeout = 12 * kMillisecond;
  DurationNs reliability_window = 500 * kMillisecond;
  Queueing queue = Queueing::lcfs;
};

std::string_view to_string(ProtocolName name);
std::optional<ProtocolName> parse_protocol_name(std::string_view text);
std::string_view to_string(ErrorMetric metric);
std::optional<ErrorMetric> parse_error_metric(std::string_view text);

}  // namespace ncsmac::sim
