#include "ncsmac/mac/data_frame_sequencer.hpp"

#include <stdexcept>
#include <string>

namespace ncsmac::mac {

DataFrameSequencer::DataFrameSequencer(LoopId loop) : loop_(loop) {
  if (loop == no_loop || loop > max_loop_id) {
    throw std::invalid_argument("node MAC: loop id " + std::to_string(loop) + " is outside 1.." +
                                std::to_string(max_loop_id));
  }
}

void DataFrameSequencer::throw_wrong_loop(LoopId got) const {
  throw std::invalid_argument("node MAC of loop " + std::to_string(loop_) +
                              " was handed an update of loop " + std::to_string(got));
}

}  // namespace ncsmac::mac
