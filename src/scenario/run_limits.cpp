#include "ncsmac/scenario/run_limits.hpp"

#include <fmt/format.h>
#include <string>

namespace ncsmac {
namespace {

// Measured on stores of 1000 repetitions of pMEF (N = 2 and 15, no traces): about 100 bytes
// per repetition row and 95 per loop row, keys and index entries included; rounded up.
constexpr double kRepetitionRowBytes = 150;
constexpr double kLoopRowBytes = 100;
// A trace stores a double (8 bytes) per step and value, AoI included; a store of 200
// repetitions of one traced scalar loop (200 steps, 4 values) took 1.3 times that, the rest
// being pages and the row's key.
constexpr double kTraceValueBytes = 8 * 1.3;
constexpr double kTraceRowBytes = 100;

}  // namespace

double loop_steps(std::size_t loops, double steps, std::size_t repetitions) {
  return static_cast<double>(loops) * steps * static_cast<double>(repetitions);
}

double estimated_store_bytes(std::size_t loops, std::size_t repetitions, std::size_t traced_loops,
                             Step stored_trace_steps, std::size_t values_per_trace_step) {
  const double per_repetition =
      kRepetitionRowBytes + kLoopRowBytes * static_cast<double>(loops) +
      static_cast<double>(traced_loops) *
          (kTraceRowBytes + static_cast<double>(stored_trace_steps) *
                                static_cast<double>(values_per_trace_step + 1) * kTraceValueBytes);
  return per_repetition * static_cast<double>(repetitions);
}

std::string work_text(double loop_steps) { return fmt::format("{:.3g}", loop_steps); }

std::string bytes_text(double bytes) {
  if (bytes < 1e3) return fmt::format("{:.0f} B", bytes);
  if (bytes < 1e6) return fmt::format("{:.1f} kB", bytes / 1e3);
  if (bytes < 1e9) return fmt::format("{:.1f} MB", bytes / 1e6);
  return fmt::format("{:.1f} GB", bytes / 1e9);
}

}  // namespace ncsmac
