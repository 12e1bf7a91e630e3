#include "ncsmac/testbed/node_radio_process.hpp"
#include "testbed_commands.hpp"
#include "testbed_process.hpp"

namespace ncsmac::cli {

void add_radio_command(CLI::App& app) {
  add_testbed_process_command(
      app, "radio",
      "Testbed process: one loop's radio, the scenario protocol's node MAC in real time", true,
      [](const TestbedProcessContext& c) {
        auto process = std::make_shared<testbed::NodeRadioProcess>(c.io, c.setup, c.clock, c.ports,
                                                                   c.address, c.loop);
        return ProcessReportFn([process] { return process->report(); });
      });
}

}  // namespace ncsmac::cli
