// `ncsmac bound FILE.toml [--set key=value]... [--json] [--max-age K]`: for every sweep point
// of a scenario, the lower bound on the network-mean MSE and nMSE that no scheduler with at
// most one transmission per slot can beat (docs/bound.md), with the per-loop delivery rates of
// the relaxation at the bound.
#pragma once

#include <CLI/CLI.hpp>

namespace ncsmac::cli {

void add_bound_command(CLI::App& app);

}  // namespace ncsmac::cli
