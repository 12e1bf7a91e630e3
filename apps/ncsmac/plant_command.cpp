#include "ncsmac/testbed/plant_process.hpp"
#include "testbed_commands.hpp"
#include "testbed_process.hpp"

namespace ncsmac::cli {

void add_plant_command(CLI::App& app) {
  add_testbed_process_command(
      app, "plant",
      "Testbed process: one loop's plant in real time, over UDP to its radio and controller", true,
      [](const TestbedProcessContext& c) {
        auto process = std::make_shared<testbed::PlantProcess>(c.io, c.setup, c.clock, c.ports,
                                                               c.address, c.loop, c.done);
        process->start();
        return ProcessReportFn([process] { return process->report(); });
      });
}

}  // namespace ncsmac::cli
