// Frames hold their state and schedule inline (mac/frame.hpp): decoding, copying and sending
// frames allocates nothing, also for the largest frames the wire format allows. Checked by
// counting the calls of the global operator new, which this test program replaces (its own
// program, so that no other test runs with the replacement).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "ncsmac/mac/aloha_node.hpp"
#include "ncsmac/mac/beacon_schedule_gateway.hpp"
#include "ncsmac/mac/mac_actions.hpp"
#include "ncsmac/mac/polling_node.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace {

std::size_t allocations = 0;

void* counted_allocation(std::size_t size_bytes) {
  ++allocations;
  if (void* p = std::malloc(size_bytes == 0 ? 1 : size_bytes)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size_bytes) { return counted_allocation(size_bytes); }
void* operator new[](std::size_t size_bytes) { return counted_allocation(size_bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace ncsmac::mac {
namespace {

// The number of operator new calls that `work` makes.
template <typename Work>
std::size_t allocations_of(Work&& work) {
  const std::size_t before = allocations;
  work();
  return allocations - before;
}

Frame max_beacon() {
  Schedule schedule(max_frame_length_slots);
  for (std::size_t slot = 0; slot < schedule.size(); ++slot) {
    schedule[slot] = static_cast<LoopId>(slot % 15 + 1);
  }
  return Frame{{7, gateway_address, broadcast_address},
               Beacon{static_cast<std::uint16_t>(max_frame_length_slots), 10'000, 60, schedule}};
}

Frame max_data_frame() {
  return Frame{{9, node_address(3), gateway_address}, Data{3, 5, 40, UpdateState(16, -1.5)}};
}

Data scalar_update(Step step) {
  return Data{1, static_cast<std::uint32_t>(step), step, {0.25 * static_cast<double>(step)}};
}

TEST(FrameAllocations, TheCountCatchesAnAllocation) {
  EXPECT_EQ(allocations_of([] { std::vector<double> v(3); }), 1u);
}

TEST(FrameAllocations, DecodingTheLargestBeaconAndDataFramesAllocatesNothing) {
  for (const Frame& frame : {max_beacon(), max_data_frame()}) {
    const std::vector<std::uint8_t> bytes = encode(frame);
    Frame decoded = max_data_frame();
    const std::size_t count = allocations_of([&] {
      DecodeResult result = decode(bytes);
      if (result.ok()) decoded = result.frame();
    });
    EXPECT_EQ(count, 0u) << name(frame.type());
    EXPECT_EQ(decoded, frame);
  }
}

TEST(FrameAllocations, CopyingAndSizingFramesAllocatesNothing) {
  const Frame beacon = max_beacon();
  const Frame data = max_data_frame();
  std::size_t bytes = 0;
  const std::size_t count = allocations_of([&] {
    Frame copy = beacon;
    copy = data;  // a beacon's element becomes a data frame's
    copy = beacon;
    bytes = encoded_size(copy) + encoded_size(data);
  });
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(bytes, frame_overhead_bytes + 16 + 2 * 1024 + frame_overhead_bytes + 15 + 8 * 16);
}

// Once the runtime's MacActions has grown, nodes and gateways fill it without allocating:
// clear() keeps the lists' capacity.
TEST(FrameAllocations, SendingDataFramesAndBeaconsIntoAClearedMacActionsAllocatesNothing) {
  AlohaNode aloha(1);
  PollingNode polling(1);
  const Frame poll{{0, gateway_address, node_address(1)}, Poll{1}};
  BeaconScheduleGatewayConfig config;
  config.frame_length_slots = 1024;
  BeaconScheduleGateway gateway(config, 3);
  MacActions out;
  gateway.start(0, out);
  aloha.handle_update(0, scalar_update(0), out);
  polling.handle_update(0, scalar_update(0), out);
  polling.handle_frame(0, poll, out);
  out.clear();
  std::size_t frames = 0;
  const std::size_t count = allocations_of([&] {
    for (Step step = 1; step <= 100; ++step) {
      const TimeNs now = step * 10 * kMillisecond;
      aloha.handle_update(now, scalar_update(step), out);
      polling.handle_update(now, scalar_update(step), out);
      polling.handle_frame(now, poll, out);
      if (step % 50 == 0) gateway.handle_timer(*gateway.next_wakeup(), out);
      frames += out.transmit.size();
      out.clear();
    }
  });
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(frames, 202u);  // 100 ALOHA frames, 100 poll answers, 2 beacons
}

}  // namespace
}  // namespace ncsmac::mac
