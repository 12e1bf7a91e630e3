// The data frames one node sends (paper, subsection "Synchronization": the MAC header carries
// type, sequence number, source and destination). Shared by the random-access nodes so that
// all of them number and address their frames alike:
//   header.sequence     the node's frame counter: 0 for its first frame, +1 per frame sent
//                       (a re-sent update gets a new number), wrapping at 2^16;
//   header.source       node_address(loop);
//   header.destination  gateway_address.
#pragma once

#include <cstdint>
#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

class DataFrameSequencer {
 public:
  // `loop` 1..max_loop_id; std::invalid_argument otherwise.
  explicit DataFrameSequencer(LoopId loop);

  // Appends to `transmit` the next frame carrying `update`, which must belong to this node's
  // loop (std::invalid_argument otherwise: the runtime connected the wrong plant), built in
  // place (MacActions::transmit).
  void send(const Data& update, std::vector<Frame>& transmit) {
    check_loop(update);
    transmit.emplace_back(MacHeader{next_sequence_, node_address(loop_), gateway_address}, update);
    ++next_sequence_;  // unsigned: wraps at 2^16 as the header field does
  }
  // Throws std::invalid_argument unless `update.loop_id` is this node's loop; for checks at
  // handle_update, before the update is stored.
  void check_loop(const Data& update) const {
    if (update.loop_id != loop_) throw_wrong_loop(update.loop_id);
  }

  LoopId loop() const { return loop_; }

 private:
  [[noreturn]] void throw_wrong_loop(LoopId got) const;

  LoopId loop_;
  std::uint16_t next_sequence_ = 0;
};

}  // namespace ncsmac::mac
