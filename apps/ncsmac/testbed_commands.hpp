// The testbed's subcommands (docs/testbed.md), one per file: the processes `plant`,
// `controller`, `radio`, `gateway`, `air`, and the orchestrator `testbed`, which starts them.
#pragma once

#include <CLI/CLI.hpp>

namespace ncsmac::cli {

void add_plant_command(CLI::App& app);
void add_controller_command(CLI::App& app);
void add_radio_command(CLI::App& app);
void add_gateway_command(CLI::App& app);
void add_air_command(CLI::App& app);
void add_testbed_command(CLI::App& app);

}  // namespace ncsmac::cli
