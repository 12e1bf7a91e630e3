#include "ncsmac/testbed/testbed_setup.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::testbed {

const TestbedLoop& TestbedSetup::loop(mac::LoopId id) const {
  if (id == 0 || id > loops.size()) {
    throw std::out_of_range(fmt::format("loop {}: the scenario has loops 1..{}", id, loops.size()));
  }
  return loops[id - 1];
}

DurationNs sampling_phase(const TestbedSetup& setup, mac::LoopId id) {
  if (!setup.random_phases) return 0;
  RandomStream timing(setup.seed, StreamPurpose::timing, id, setup.repetition);
  return static_cast<DurationNs>(timing.below(static_cast<std::uint64_t>(setup.sample_period)));
}

TimeNs sampling_instant(const TestbedSetup& setup, mac::LoopId id, Step t) {
  return sampling_phase(setup, id) + t * setup.sample_period;
}

}  // namespace ncsmac::testbed
