// The UDP ports of one testbed run, all on one address (loopback unless asked otherwise):
// from a base port, the air, the gateway, then one port per loop for its radio, its plant and
// its controller. Every process derives every other process's port from (base, N), so the
// orchestrator hands each child one number.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::testbed {

class PortLayout {
 public:
  // std::invalid_argument when the ports would pass 65535 or base is 0.
  PortLayout(std::uint16_t base, std::size_t loop_count);

  std::uint16_t air() const { return base_; }
  std::uint16_t gateway() const { return static_cast<std::uint16_t>(base_ + 1); }
  std::uint16_t radio(mac::LoopId loop) const { return offset(1, loop); }
  std::uint16_t plant(mac::LoopId loop) const { return offset(1 + loops_, loop); }
  std::uint16_t controller(mac::LoopId loop) const { return offset(1 + 2 * loops_, loop); }
  // The port of radio `id` as the air numbers radios: 0 the gateway, i loop i's node.
  std::uint16_t radio_or_gateway(std::uint16_t id) const { return id == 0 ? gateway() : radio(id); }

  std::uint16_t base() const { return base_; }
  std::size_t loop_count() const { return loops_; }
  // How many ports from base the layout uses: 2 + 3N.
  std::size_t size() const { return 2 + 3 * loops_; }

 private:
  std::uint16_t offset(std::size_t block, mac::LoopId loop) const;
  std::uint16_t base_;
  std::size_t loops_;
};

}  // namespace ncsmac::testbed
