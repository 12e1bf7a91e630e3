// How long a frame is on the air, as the simulator decides it: the scenario's data or control
// airtime when set, else the medium's preamble + 8·bytes / bit rate of the frame's
// wire-format encoding (medium::Medium::airtime).
#pragma once

#include "ncsmac/mac/frame.hpp"
#include "ncsmac/medium/medium.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"

namespace ncsmac::testbed {

class AirtimeModel {
 public:
  explicit AirtimeModel(const TestbedSetup& setup);
  DurationNs of(const mac::Frame& frame) const;

 private:
  std::optional<DurationNs> data_, control_;
  medium::Medium medium_;
};

}  // namespace ncsmac::testbed
