#include "testbed_flowgraph.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>

#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::cli {
namespace {

// Debian's GNU Radio is a module of Debian's python3 (another python3 may come first on PATH).
constexpr const char* kPython = "/usr/bin/python3";

std::string milliseconds(DurationNs ns) {
  return fmt::format("{}", static_cast<double>(ns) / 1e6);
}

// Where the build put the module and the flowgraph's source: set by CMake when it builds the
// module (NCSMAC_WITH_GNURADIO).
#if defined(NCSMAC_GNURADIO_PYTHON_DIR) && defined(NCSMAC_VIRTUAL_AIR_SCRIPT)
constexpr const char* kPythonDir = NCSMAC_GNURADIO_PYTHON_DIR;
constexpr const char* kScript = NCSMAC_VIRTUAL_AIR_SCRIPT;
#else
constexpr const char* kPythonDir = nullptr;
constexpr const char* kScript = nullptr;
#endif

void require_module_built() {
  if (kPythonDir == nullptr) {
    throw std::runtime_error(
        "--radio gnuradio: this ncsmac was built without the GNU Radio module; install "
        "gnuradio, gnuradio-dev, libuhd-dev and pybind11-dev (scripts/apt-packages.txt), "
        "configure again with -DNCSMAC_GNURADIO=AUTO or ON and build the target ncsmac_python");
  }
}

}  // namespace

void prepare_gnuradio_module() {
  require_module_built();
  const char* old = std::getenv("PYTHONPATH");
  const std::string path =
      old == nullptr || *old == '\0' ? std::string(kPythonDir) : fmt::format("{}:{}", kPythonDir, old);
  setenv("PYTHONPATH", path.c_str(), 1);
  setenv("GR_CONF_LOG_LOG_LEVEL", "info", 0);  // Debian's default is debug
  const std::string probe =
      fmt::format("{} -c 'from gnuradio import ncsmac' >/dev/null 2>&1", kPython);
  const int status = std::system(probe.c_str());
  if (status != 0) {
    throw std::runtime_error(fmt::format(
        "--radio gnuradio: `{} -c \"from gnuradio import ncsmac\"` failed with PYTHONPATH={}; "
        "build the target ncsmac_python (cmake --build BUILD --target ncsmac_python) and check "
        "that Debian's gnuradio package is installed (scripts/apt-packages.txt)",
        kPython, kPythonDir));
  }
}

std::string protocol_block_options(const mac::ProtocolSpec& p) {
  std::string out;
  const auto add = [&out](std::string_view key, const std::string& value) {
    if (!out.empty()) out += ' ';
    out += fmt::format("{}={}", key, value);
  };
  if (p.policy) add("policy", *p.policy);
  add("metric", mac::name(p.metric));
  if (p.access_probability) add("access_probability", fmt::format("{}", *p.access_probability));
  if (p.age_threshold) add("age_threshold", std::to_string(*p.age_threshold));
  add("stagger_initial_ages", p.stagger_initial_ages ? "true" : "false");
  add("frame_length_slots", std::to_string(p.frame_length_slots));
  add("slot_ms", milliseconds(p.slot_duration));
  add("poll_timeout_ms", milliseconds(p.poll_timeout));
  add("reliability_window_ms", milliseconds(p.reliability_window));
  add("queue", p.queue == mac::QueueDiscipline::lcfs ? "lcfs" : "fcfs");
  return out;
}

FlowgraphCommand virtual_air_command(const testbed::TestbedSetup& setup, std::int64_t epoch_ns,
                                     std::uint16_t base_port, const std::string& address,
                                     const std::string& report_file) {
  require_module_built();
  FlowgraphCommand command{kPython, {kScript}};
  auto& a = command.arguments;
  a.insert(a.end(), {"--protocol", setup.protocol.name, "--options",
                     protocol_block_options(setup.protocol), "--loops",
                     std::to_string(setup.loop_count()), "--sample-period-ms",
                     milliseconds(setup.sample_period), "--seed", std::to_string(setup.seed),
                     "--repetition", std::to_string(setup.repetition), "--epoch-steady-ns",
                     std::to_string(epoch_ns), "--udp-base-port", std::to_string(base_port),
                     "--udp-address", address, "--stats-period-s", "0", "--report",
                     report_file});
  for (const testbed::TestbedLoop& loop : setup.loops) {
    a.push_back("--loop-class");
    a.push_back(loop.class_name);
  }
  return command;
}

}  // namespace ncsmac::cli
