// One simulator run of a BM_Sim scenario (bench/sim_bench_config.hpp), for counting its
// instructions under callgrind (bench/count_instructions): prints the loop-steps simulated.
//
//   sim_run PROTOCOL N [scalar|pendulum]
//   sim_run --list       the protocols, one per line
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include "sim_bench_config.hpp"

int main(int argc, char** argv) {
  using namespace ncsmac::sim;
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const ProtocolName name : kProtocols) {
      std::printf("%s\n", std::string(to_string(name)).c_str());
    }
    return 0;
  }
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: sim_run PROTOCOL N [scalar|pendulum] | sim_run --list\n");
    return 2;
  }
  try {
    const std::optional<ProtocolName> protocol = parse_protocol_name(argv[1]);
    if (!protocol) {
      std::string known;
      for (const ProtocolName name : kProtocols)
        known += (known.empty() ? "" : ", ") + std::string(to_string(name));
      std::fprintf(stderr, "sim_run: unknown protocol %s (%s)\n", argv[1], known.c_str());
      return 2;
    }
    const auto n = static_cast<std::size_t>(std::stoul(argv[2]));
    const std::string loops = argc == 4 ? argv[3] : "scalar";
    if (loops != "scalar" && loops != "pendulum") {
      std::fprintf(stderr, "sim_run: loops must be scalar or pendulum, got %s\n", loops.c_str());
      return 2;
    }
    const SimulationConfig config = make_config(*protocol, loops == "pendulum", n, bench_steps(n));
    const RunResult result = simulate(config, 0);
    // As sim_bench counts: a diverged run's last, incomplete step is not counted.
    const auto steps = result.diverged ? result.steps_simulated - 1 : result.steps_simulated;
    std::printf("%lld loop-steps\n", static_cast<long long>(steps) * static_cast<long long>(n));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
