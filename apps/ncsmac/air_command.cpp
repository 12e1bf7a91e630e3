#include "ncsmac/testbed/air_process.hpp"
#include "testbed_commands.hpp"
#include "testbed_process.hpp"

namespace ncsmac::cli {

void add_air_command(CLI::App& app) {
  add_testbed_process_command(
      app, "air", "Testbed process: the virtual air, the simulator's medium model in real time",
      false, [](const TestbedProcessContext& c) {
        auto process =
            std::make_shared<testbed::AirProcess>(c.io, c.setup, c.clock, c.ports, c.address);
        return ProcessReportFn([process] { return process->report(); });
      });
}

}  // namespace ncsmac::cli
