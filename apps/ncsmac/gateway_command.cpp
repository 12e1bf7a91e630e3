#include "ncsmac/testbed/gateway_process.hpp"
#include "testbed_commands.hpp"
#include "testbed_process.hpp"

namespace ncsmac::cli {

void add_gateway_command(CLI::App& app) {
  add_testbed_process_command(
      app, "gateway",
      "Testbed process: the gateway MAC in real time, forwarding updates to the controllers", false,
      [](const TestbedProcessContext& c) {
        auto process =
            std::make_shared<testbed::GatewayProcess>(c.io, c.setup, c.clock, c.ports, c.address);
        process->start();
        return ProcessReportFn([process] { return process->report(); });
      });
}

}  // namespace ncsmac::cli
