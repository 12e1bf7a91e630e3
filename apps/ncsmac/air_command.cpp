#include "ncsmac/testbed/air_process.hpp"
#include "testbed_commands.hpp"
#include "testbed_process.hpp"

namespace ncsmac::cli {

void add_air_command(CLI::App& app) {
  auto capture = std::make_shared<std::string>();
  CLI::App* command = add_testbed_process_command(
      app, "air", "Testbed process: the virtual air, the simulator's medium model in real time",
      false, [capture](const TestbedProcessContext& c) {
        auto process = std::make_shared<testbed::AirProcess>(c.io, c.setup, c.clock, c.ports,
                                                             c.address, *capture);
        return ProcessReportFn([process] { return process->report(); });
      });
  command->add_option("--pcap", *capture,
                      "Write every frame on the air, with its start, airtime and outcome, to this "
                      "pcap file (LINKTYPE_USER0; tools/wireshark/ncsmac.lua dissects it)");
}

}  // namespace ncsmac::cli
