// The testbed's timing report: for every measured quantity of every role (timer lateness,
// slot-start error, poll round trip, sampling-to-controller delay, ...) its count, p50, p99
// and max in µs of real (steady-clock) time, and the summed counters (datagrams lost and
// rejected, inputs missed, ...). Printed after a run and kept in the result store in two
// tables of its own, testbed_timing and testbed_counters (docs/testbed.md), which
// `ncsmac report` does not read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>

#include "ncsmac/store/result_store.hpp"
#include "testbed_run_result.hpp"

namespace ncsmac::cli {

void print_timing_report(const TestbedTiming& timing, std::ostream& out);
// One row per quantity and per counter of repetition `repetition` of point `point_id`.
void store_timing(store::ResultStore& store, std::size_t point_id, std::uint64_t repetition,
                  const TestbedTiming& timing);

}  // namespace ncsmac::cli
