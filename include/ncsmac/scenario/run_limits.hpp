// What a run scenario may ask for: the size of one repetition and of its trace, checked when
// the scenario is read (run_scenario.cpp), and the estimates of its work and of its store
// that `ncsmac run` prints and checks against the disk (docs/experiments.md, "Limits").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "ncsmac/core/step.hpp"

namespace ncsmac {

// Loops × steps of one repetition. A repetition runs on one core from start to end and a
// stopped one is lost whole; at 40..200 ns per loop-step (bench/README.md: scalar loops to
// pendulums) 1e11 loop-steps take 1..6 hours, beyond that one repetition takes days.
inline constexpr double kMaxLoopStepsPerRepetition = 1e11;

// Trace rows (one per traced loop and step) held in memory at once: a repetition keeps every
// row of its traced loops until it ends, about 200 bytes each (three small vectors), so 4e6
// rows are about 1 GB.
inline constexpr double kMaxTraceRowsInMemory = 4e6;

// Loop-steps of `repetitions` repetitions of `loops` loops and `steps` steps each, as a double
// (products of absurd inputs overflow 64 bits).
double loop_steps(std::size_t loops, double steps, std::size_t repetitions = 1);

// Bytes a result store needs for one sweep point: a row per repetition, a row per loop and
// repetition, and the stored part of each traced loop's trace (steps × (AoI + x, x̂, u)), with
// SQLite's overhead. An estimate for refusing what cannot fit, not an exact size.
double estimated_store_bytes(std::size_t loops, std::size_t repetitions,
                             std::size_t traced_loops, Step stored_trace_steps,
                             std::size_t values_per_trace_step);

// "1.2e+11" for numbers of work, "3.4 GB" for bytes: what the limits' messages print.
std::string work_text(double loop_steps);
std::string bytes_text(double bytes);

}  // namespace ncsmac
