// `ncsmac testbed --radio gnuradio`: the GNU Radio module's virtual_air flowgraph
// (gnuradio/flowgraphs/virtual_air.py, docs/radios.md) in place of the testbed's air, gateway
// and radio processes. The plants and controllers stay the testbed's: the flowgraph's nodes
// take the plants' datagrams on the radios' ports and its gateway sends the updates to the
// controllers' ports of the same PortLayout. At its end the flowgraph writes the reports of an
// "air" and a "gateway" process, which the orchestrator reads as it reads its own.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ncsmac/mac/protocol_spec.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"

namespace ncsmac::cli {

// The scenario's [protocol] keys as the MAC blocks' option string ("key=value ..."): every
// field of the spec, so that the blocks build the machine the scenario names.
std::string protocol_block_options(const mac::ProtocolSpec& protocol);

// How to start the flowgraph: Debian's python3 and its arguments.
struct FlowgraphCommand {
  std::string program;
  std::vector<std::string> arguments;
};

// Checks that the module is built and importable (std::runtime_error saying what to install
// or build otherwise) and sets PYTHONPATH for the children: once, before the first repetition.
void prepare_gnuradio_module();

// The command running virtual_air for one repetition until SIGTERM, writing its reports to
// `report_file`; std::runtime_error as prepare_gnuradio_module() without the module.
FlowgraphCommand virtual_air_command(const testbed::TestbedSetup& setup, std::int64_t epoch_ns,
                                     std::uint16_t base_port, const std::string& address,
                                     const std::string& report_file);

}  // namespace ncsmac::cli
