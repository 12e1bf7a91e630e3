// Simulator throughput: whole runs of sim::simulate (plants, controllers, node and gateway
// MACs, medium, event queue) for each of the seven protocols, lab preset with 10 ms slots
// (the ideal preset for BM_Ideal).
// One item is one simulated loop-step (one loop at one sampling instant), so items_per_second
// is loop-steps per second. A run's construction (error models, loops, MAC machines) is part
// of each iteration.
//
//   BM_Sim/<protocol>/<loops>/<N>   loops "scalar": classes easy, mid, hard repeating;
//                                   "pendulum": the built-in pendulum. N = 15: 30 s simulated
//                                   (3000 steps); N = 1000: 3 s (300 steps).
//   BM_Ideal/<protocol>/15          15 scalar loops, 30 s, the ideal preset: every loop samples
//                                   at t·T_s (one batched sampling instant per period) on a
//                                   lossless medium; the event engine (simulate_events).
//   BM_IdealBatched/<protocol>/15   the same scenarios of the scheduled protocols through
//                                   simulate(), one repetition after another (0, 1, 2, ...):
//                                   the batched ideal engine, whose first repetition records the
//                                   schedule (sim/batched_ideal_engine.hpp). bench/compare_numpy
//                                   measures both.
//   BM_Scaling/<protocol>/<N>       3 s simulated, N = 15, 100, 1000, scalar loops, for one
//                                   scheduled (round_robin) and one polling (pmef) protocol;
//                                   the complexity fit reports the cost per run (= per 3
//                                   simulated seconds) as a function of N.
//
// Divergence: the threshold is raised to infinity, so a run ends early only when a state
// overflows to inf/NaN. Items are counted from RunResult::steps_simulated, and for a diverged
// run the last (incomplete) step is not counted: loop-steps = (steps_simulated − 1) × N.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "sim_bench_config.hpp"

namespace ncsmac::sim {
namespace {

// How an iteration runs: simulate(config, 0) each time, the event engine alone, or simulate()
// for repetitions 0, 1, 2, ... (the batched ideal engine's case: many repetitions).
enum class Runs { simulate, events, repetitions };

void run_simulations(benchmark::State& state, const SimulationConfig& config,
                     Runs how = Runs::simulate) {
  const auto n = static_cast<std::int64_t>(config.loops.size());
  std::int64_t loop_steps = 0;
  std::int64_t runs = 0;
  std::int64_t diverged = 0;
  double mean_aoi = 0;
  for (auto _ : state) {
    RunResult result = how == Runs::events        ? simulate_events(config, 0)
                       : how == Runs::repetitions ? simulate(config, static_cast<std::uint64_t>(runs))
                                                  : simulate(config, 0);
    const Step counted = result.diverged ? result.steps_simulated - 1 : result.steps_simulated;
    loop_steps += counted * n;
    diverged += result.diverged ? 1 : 0;
    mean_aoi = result.network.mean_aoi;
    ++runs;
    benchmark::DoNotOptimize(result);
  }
  state.SetItemsProcessed(loop_steps);
  state.counters["loops"] = static_cast<double>(n);
  state.counters["steps_per_run"] =
      runs > 0 ? static_cast<double>(loop_steps) / static_cast<double>(runs * n) : 0.0;
  state.counters["diverged_runs"] = static_cast<double>(diverged);
  state.counters["mean_aoi"] = mean_aoi;
  // Wall-clock cost of one simulated second of the whole network.
  state.counters["sim_s"] = benchmark::Counter(
      static_cast<double>(loop_steps) / static_cast<double>(n) *
          (static_cast<double>(config.sample_period) * 1e-9),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void register_all() {
  for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
    const std::string name(protocol.name);
    struct Case {
      const char* loops;
      std::size_t n;
    };
    for (const Case c : {Case{"scalar", 15}, Case{"scalar", 1000}, Case{"pendulum", 15}}) {
      const bool pendulum = std::string(c.loops) == "pendulum";
      const SimulationConfig config = make_config(name, pendulum, c.n, bench_steps(c.n));
      benchmark::RegisterBenchmark(
          ("BM_Sim/" + name + "/" + c.loops + "/" + std::to_string(c.n)).c_str(),
          [config](benchmark::State& state) { run_simulations(state, config); })
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
    const std::string name(protocol.name);
    const SimulationConfig config = make_config(name, false, 15, bench_steps(15), "ideal");
    benchmark::RegisterBenchmark(
        ("BM_Ideal/" + name + "/15").c_str(),
        [config](benchmark::State& state) { run_simulations(state, config, Runs::events); })
        ->Unit(benchmark::kMillisecond);
  }
  for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
    if (!mac::is_scheduled(protocol.mechanism)) continue;
    const std::string name(protocol.name);
    const SimulationConfig config = make_config(name, false, 15, bench_steps(15), "ideal");
    benchmark::RegisterBenchmark(
        ("BM_IdealBatched/" + name + "/15").c_str(),
        [config](benchmark::State& state) { run_simulations(state, config, Runs::repetitions); })
        ->Unit(benchmark::kMillisecond);
  }
  for (const char* protocol : {"round_robin", "pmef"}) {
    auto* bench = benchmark::RegisterBenchmark(
        ("BM_Scaling/" + std::string(protocol)).c_str(),
        [protocol](benchmark::State& state) {
          const auto n = static_cast<std::size_t>(state.range(0));
          const SimulationConfig config = make_config(protocol, false, n, 300);
          run_simulations(state, config);
          state.SetComplexityN(state.range(0));
        });
    bench->Arg(15)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oAuto);
  }
}

}  // namespace
}  // namespace ncsmac::sim

int main(int argc, char** argv) {
  ncsmac::sim::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
