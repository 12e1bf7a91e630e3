// `ncsmac protocols [--json]`: the registered MAC protocols (mac/protocol_registry.hpp) with
// their mechanism, scheduling policy, what the factory decides by default, and a description.
#pragma once

#include <CLI/CLI.hpp>

namespace ncsmac::cli {

void add_protocols_command(CLI::App& app);

}  // namespace ncsmac::cli
