// Control-layer throughput: one loop-step is, at one sampling instant, the plant's noise draw
// and state update, the controller's estimate and LQR input, the MSE/nMSE lookups and the
// KPI accumulation (ControlLoop::control), plus an update offered to the estimator every
// `delivery_period` steps (1: every step, as under light load; 20: as round robin with N = 20).
// Reported as items (loop-steps) per second.
#include <benchmark/benchmark.h>

#include "ncsmac/control/control_loop.hpp"
#include "ncsmac/control/loop_catalogue.hpp"

namespace ncsmac {
namespace {

void run_loop_steps(benchmark::State& state, const char* class_name) {
  const LoopClass loop_class = builtin_loop_class(class_name);
  const LqrDesign design = design_lqr(loop_class.system);
  const auto delivery_period = static_cast<Step>(state.range(0));
  // A window that covers the whole run, so that every step does the metrics work.
  ControlLoop loop(loop_class.system, design, NoiseStream(1, 1),
                   Vector::Zero(loop_class.system.state_dim()),
                   EvaluationWindow{0, std::numeric_limits<Step>::max()});
  Vector last_sample = loop.sample();
  for (auto _ : state) {
    const Step t = loop.step();
    if (delivery_period > 0 && t > 0 && t % delivery_period == 0) {
      loop.offer_update(t - 1, last_sample);
    }
    last_sample = loop.sample();
    loop.control();
    benchmark::DoNotOptimize(loop.input().data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["mean_aoi"] = loop.metrics().mean_aoi();
}

void BM_ScalarLoopStep(benchmark::State& state) { run_loop_steps(state, "hard"); }
void BM_PendulumLoopStep(benchmark::State& state) { run_loop_steps(state, "pendulum"); }

// Argument: delivery period in steps.
BENCHMARK(BM_ScalarLoopStep)->Arg(1)->Arg(5)->Arg(20);
BENCHMARK(BM_PendulumLoopStep)->Arg(1)->Arg(5)->Arg(20);

}  // namespace
}  // namespace ncsmac
