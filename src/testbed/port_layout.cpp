#include "ncsmac/testbed/port_layout.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace ncsmac::testbed {

PortLayout::PortLayout(std::uint16_t base, std::size_t loop_count)
    : base_(base), loops_(loop_count) {
  if (base == 0) throw std::invalid_argument("base port 0: allowed is 1..65535");
  if (static_cast<std::size_t>(base) + size() - 1 > 65535) {
    throw std::invalid_argument(
        fmt::format("base port {}: {} loops need ports {}..{}, beyond 65535", base, loop_count,
                    base, static_cast<std::size_t>(base) + size() - 1));
  }
}

std::uint16_t PortLayout::offset(std::size_t block, mac::LoopId loop) const {
  if (loop == 0 || loop > loops_) {
    throw std::out_of_range(fmt::format("loop {}: the layout has loops 1..{}", loop, loops_));
  }
  return static_cast<std::uint16_t>(base_ + block + loop);
}

}  // namespace ncsmac::testbed
