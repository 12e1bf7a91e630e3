// The simulator's memory per loop stays within the bound bench/README.md states ("N up to
// 10^5 loops", session of 2026-12-23): the heap bytes live at the peak of a run, from its
// construction to its result, grow with N by at most that many bytes per loop. Measured by
// replacing the global operator new (this program's own, so that no other test runs with the
// replacement) and taking the difference between N = 1000 and N = 3000, so that what does not
// grow with N (the gateway's tables, the event queue, the medium's frames in flight) drops out.
// Eigen allocates with malloc, unseen here: these runs have scalar loops only, which hold no
// Eigen object per loop (control/scalar_loop_batch.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>

#include "sim/sim_test_support.hpp"
#include "ncsmac/sim/simulator.hpp"

namespace {

// Each block carries its size in a header of one max_align_t, so that delete can count it.
constexpr std::size_t kHeader = alignof(std::max_align_t);
std::size_t live_bytes = 0;
std::size_t peak_bytes = 0;

void* counted_allocation(std::size_t size_bytes) {
  auto* block = static_cast<unsigned char*>(std::malloc(size_bytes + kHeader));
  if (block == nullptr) throw std::bad_alloc();
  *reinterpret_cast<std::size_t*>(block) = size_bytes;
  live_bytes += size_bytes;
  peak_bytes = std::max(peak_bytes, live_bytes);
  return block + kHeader;
}

void counted_free(void* p) noexcept {
  if (p == nullptr) return;
  unsigned char* block = static_cast<unsigned char*>(p) - kHeader;
  live_bytes -= *reinterpret_cast<std::size_t*>(block);
  std::free(block);
}

}  // namespace

// Every form a standard container or algorithm may call, the nothrow ones included
// (std::stable_sort's buffer): AddressSanitizer replaces each form it is not given, and a block
// from its allocator must never reach counted_free.
void* operator new(std::size_t size_bytes) { return counted_allocation(size_bytes); }
void* operator new[](std::size_t size_bytes) { return counted_allocation(size_bytes); }
void* operator new(std::size_t size_bytes, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size_bytes);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size_bytes, const std::nothrow_t& tag) noexcept {
  return operator new(size_bytes, tag);
}
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_free(p); }

namespace ncsmac::sim {
namespace {

// The peak of the heap bytes a run of `config` adds to what was live before it.
std::size_t peak_bytes_of_run(const SimulationConfig& config) {
  const std::size_t before = live_bytes;
  peak_bytes = live_bytes;
  const RunResult result = simulate(config, 0);
  EXPECT_EQ(result.steps_simulated, config.step_count);
  return peak_bytes - before;
}

SimulationConfig config_of(const std::string& protocol, const std::string& preset, std::size_t n) {
  SimulationConfig config =
      testing::make_config(n, testing::spec_of(protocol), preset, {"easy", "mid", "hard"});
  config.step_count = 60;
  config.window = EvaluationWindow{10, 49};
  config.divergence_threshold = std::numeric_limits<double>::infinity();
  return config;
}

struct MemoryCase {
  std::string protocol;
  std::string preset;
};

class SimulatorMemory : public ::testing::TestWithParam<MemoryCase> {};

// bench/README.md's bound for scalar loops with LCFS buffers and the default reliability
// window: 3,072 bytes per loop plus 4 bytes per slot of a beacon frame for the beacon-based
// protocols (each node keeps the last beacon's schedule); the runs here measure 2,230-2,550
// (the node machine ~0.5 KiB, the loop's record in the ScalarLoopBatch ~0.4 KiB, its result
// twice, the radio, the medium's links, the gateway's trackers).
constexpr std::size_t kBytesPerLoop = 3072;
constexpr std::size_t kBytesPerScheduleSlot = 4;
constexpr std::size_t kFrameLengthSlots = 20;  // the presets' beacon frame (docs/protocols.md)

TEST_P(SimulatorMemory, PeakHeapPerLoopStaysWithinTheBound) {
  const MemoryCase& c = GetParam();
  const std::size_t small = peak_bytes_of_run(config_of(c.protocol, c.preset, 1000));
  const std::size_t large = peak_bytes_of_run(config_of(c.protocol, c.preset, 3000));
  ASSERT_GT(large, small);
  const std::size_t per_loop = (large - small) / 2000;
  RecordProperty("bytes_per_loop", std::to_string(per_loop));
  const bool beacons = c.protocol == "round_robin" || c.protocol == "mef";
  EXPECT_LE(per_loop, kBytesPerLoop + (beacons ? kBytesPerScheduleSlot * kFrameLengthSlots : 0))
      << c.protocol << " " << c.preset;
}

INSTANTIATE_TEST_SUITE_P(
    ScheduledProtocols, SimulatorMemory,
    ::testing::Values(MemoryCase{"round_robin", "ideal"}, MemoryCase{"round_robin", "lab"},
                      MemoryCase{"mef", "lab"}, MemoryCase{"pmef", "ideal"},
                      MemoryCase{"pmef", "lab"}, MemoryCase{"wifresh", "lab"},
                      MemoryCase{"slotted_aloha", "lab"}),
    [](const ::testing::TestParamInfo<MemoryCase>& param) {
      return param.param.protocol + "_" + param.param.preset;
    });

}  // namespace
}  // namespace ncsmac::sim
