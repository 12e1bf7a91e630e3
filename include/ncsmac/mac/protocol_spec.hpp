// Which MAC protocol a network runs and its parameters (paper section "MAC Protocols"), as a
// scenario file or a runtime's command line gives them. Unset optional values are decided by
// the protocol factory (mac/protocol_factory.hpp), once, for every runtime.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/ranking_policy.hpp"
#include "ncsmac/mac/update_buffer.hpp"

namespace ncsmac::mac {

struct ProtocolSpec {
  // A registered protocol's name (mac/protocol_registry.hpp), e.g. "pmef".
  std::string name = "pmef";
  // Scheduled protocols: the scheduling policy (mac/policy_registry.hpp, e.g. "max_age") in
  // place of the protocol's own; unset: the protocol's (the factory's spec() then names it).
  std::optional<std::string> policy;
  // What the ranking policies of MEF and pMEF rank by: nMSE (the paper's proposal), MSE, AoI
  // or the control cost tr(M Σ(Δ)) (mac/ranking_policy.hpp).
  RankingMetric metric = RankingMetric::nmse;
  // SA and ADRA: access probability p in [0, 1] (default: SA 1/N, ADRA the constrained optimum).
  std::optional<double> access_probability;
  // ADRA: age threshold δ ≥ 1 in sampling periods (default: the constrained optimum).
  std::optional<int> age_threshold;
  // ADRA: stagger the nodes' starting ages over [0, δ) so they do not all reach δ together.
  bool stagger_initial_ages = true;
  // Slotted mechanisms (SA, ADRA, RR, MEF): a beacon every frame_length_slots slots.
  std::uint16_t frame_length_slots = 20;
  DurationNs slot_duration = 10 * kMillisecond;
  // Polling mechanisms (WiFresh, pMEF): a poll unanswered this long is given up.
  DurationNs poll_timeout = 12 * kMillisecond;
  // The window of the channel reliability estimate r^ch (eq. channelrel).
  DurationNs reliability_window = 500 * kMillisecond;
  QueueDiscipline queue = QueueDiscipline::lcfs;
};

}  // namespace ncsmac::mac
