// What the result store keeps about a sweep point besides its repetitions: its parameters,
// the models of its loop classes with their MSE/nMSE tables, and the closed-form references
// for its protocol (docs/results-store.md, tables loop_classes, error_model, theory).
#pragma once

#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/scenario/sweep.hpp"
#include "ncsmac/store/result_store.hpp"

namespace ncsmac::experiment {

// MSE and nMSE are tabulated for Δ = 1..kErrorModelAges.
inline constexpr Step kErrorModelAges = 30;

store::PointRecord point_record(const SweepPoint& point, const RunScenario& scenario);

}  // namespace ncsmac::experiment
