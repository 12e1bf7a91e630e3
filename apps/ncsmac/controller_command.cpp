#include "ncsmac/testbed/controller_process.hpp"
#include "testbed_commands.hpp"
#include "testbed_process.hpp"

namespace ncsmac::cli {

void add_controller_command(CLI::App& app) {
  add_testbed_process_command(
      app, "controller",
      "Testbed process: one loop's controller (remote estimator, LQR, KPIs) in real time", true,
      [](const TestbedProcessContext& c) {
        auto process = std::make_shared<testbed::ControllerProcess>(c.io, c.setup, c.clock, c.ports,
                                                                    c.address, c.loop, c.done);
        process->start();
        return ProcessReportFn([process] { return process->report(); });
      });
}

}  // namespace ncsmac::cli
