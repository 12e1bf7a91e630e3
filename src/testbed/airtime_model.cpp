#include "ncsmac/testbed/airtime_model.hpp"

#include <variant>

#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::testbed {

AirtimeModel::AirtimeModel(const TestbedSetup& setup)
    : data_(setup.data_airtime),
      control_(setup.control_airtime),
      medium_(setup.medium, 1, setup.seed) {}

DurationNs AirtimeModel::of(const mac::Frame& frame) const {
  const bool is_data = std::holds_alternative<mac::Data>(frame.payload);
  if (is_data && data_) return *data_;
  if (!is_data && control_) return *control_;
  return medium_.airtime(mac::encoded_size(frame));
}

}  // namespace ncsmac::testbed
