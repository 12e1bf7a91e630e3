// A node of the polling protocols, WiFresh and pMEF (paper, "WiFresh"): it keeps the newest
// status update its plant handed over and answers every poll addressed to its loop with it,
// also when that update was sent before (the GW asks for "the freshest packet"; the GW's
// GatewayAgeTracker ignores a repeat). It never transmits unasked and needs no timer.
#pragma once

#include <cstdint>
#include <optional>

#include "ncsmac/mac/node_mac.hpp"
#include "ncsmac/mac/time_contract.hpp"

namespace ncsmac::mac {

class PollingNode final : public NodeMac {
 public:
  // loop 1..max_loop_id (std::invalid_argument).
  explicit PollingNode(LoopId loop);

  bool handle_update(TimeNs now, const Data& update, MacActions& out) override;
  // Every sample returns false: counted, and the last one kept, at once.
  std::uint32_t handle_updates(TimeNs first, DurationNs period, std::uint32_t count, Data& update,
                               MacActions& out) override;
  // A Poll from the GW for this loop (source gateway_address, destination its address or
  // broadcast, loop_id its loop) is answered at once with the newest update; without any
  // update yet it is not answered. Every other frame is ignored.
  void handle_frame(TimeNs now, const Frame& frame, MacActions& out) override;
  void handle_timer(TimeNs now, MacActions& out) override;
  std::optional<TimeNs> next_wakeup() const override { return std::nullopt; }
  LoopId loop() const override { return loop_; }

  const std::optional<Data>& newest_update() const { return newest_; }
  const std::optional<Data>& last_sent_update() const { return last_sent_; }

 private:
  CallTimeCheck time_;  // now never decreases between calls (mac/time_contract.hpp)
  LoopId loop_;
  std::optional<Data> newest_;
  std::optional<Data> last_sent_;
  std::uint16_t next_sequence_ = 0;
  bool newest_unsent_ = false;  // newest_ was not sent yet: a new update drops it
};

}  // namespace ncsmac::mac
