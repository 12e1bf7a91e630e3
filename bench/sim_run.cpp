// One simulator run of a BM_Sim scenario (bench/sim_bench_config.hpp), for counting its
// instructions under callgrind (bench/count_instructions) and for the scaling table of
// bench/README.md: prints the loop-steps simulated, then the CPU seconds of simulate() (the
// run's construction included, the configuration's not), the process's peak RSS before the
// run (with the configuration built) and at its end.
//
//   sim_run PROTOCOL N [scalar|pendulum] [lab|ideal]   (default scalar, lab)
//   sim_run --list       the protocols, one per line
#include <sys/resource.h>

#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <exception>
#include <string>

#include "ncsmac/mac/protocol_registry.hpp"
#include "sim_bench_config.hpp"

int main(int argc, char** argv) {
  using namespace ncsmac::sim;
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const ncsmac::mac::ProtocolInfo& protocol : ncsmac::mac::registered_protocols()) {
      std::printf("%.*s\n", static_cast<int>(protocol.name.size()), protocol.name.data());
    }
    return 0;
  }
  if (argc < 3 || argc > 5) {
    std::fprintf(stderr, "usage: sim_run PROTOCOL N [scalar|pendulum] [lab|ideal] | sim_run --list\n");
    return 2;
  }
  try {
    if (ncsmac::mac::find_protocol(argv[1]) == nullptr) {
      std::fprintf(stderr, "sim_run: unknown protocol %s (%s)\n", argv[1],
                   ncsmac::mac::registered_protocol_names().c_str());
      return 2;
    }
    const auto n = static_cast<std::size_t>(std::stoul(argv[2]));
    const std::string loops = argc >= 4 ? argv[3] : "scalar";
    if (loops != "scalar" && loops != "pendulum") {
      std::fprintf(stderr, "sim_run: loops must be scalar or pendulum, got %s\n", loops.c_str());
      return 2;
    }
    const std::string preset = argc == 5 ? argv[4] : "lab";
    if (preset != "lab" && preset != "ideal") {
      std::fprintf(stderr, "sim_run: preset must be lab or ideal, got %s\n", preset.c_str());
      return 2;
    }
    const SimulationConfig config =
        make_config(argv[1], loops == "pendulum", n, bench_steps(n), preset);
    const auto cpu_seconds = [] {
      timespec t{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
      return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    };
    const auto peak_rss_kib = [] {
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      return usage.ru_maxrss;
    };
    const long config_rss_kib = peak_rss_kib();  // the process with its configuration
    const double cpu_before = cpu_seconds();
    const RunResult result = simulate(config, 0);
    const double cpu_run = cpu_seconds() - cpu_before;
    // As sim_bench counts: a diverged run's last, incomplete step is not counted.
    const auto steps = result.diverged ? result.steps_simulated - 1 : result.steps_simulated;
    std::printf("%lld loop-steps\n", static_cast<long long>(steps) * static_cast<long long>(n));
    std::printf("%lld steps\n%.6f cpu_s\n%ld config_rss_kib\n%ld peak_rss_kib\n",
                static_cast<long long>(steps), cpu_run, config_rss_kib, peak_rss_kib());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
