// `ncsmac run FILE.toml [--set key=value]... [--json] [--threads N]`: runs a scenario's
// repetitions in parallel and prints the KPIs with 99 % confidence intervals.
#pragma once

#include <CLI/CLI.hpp>

namespace ncsmac::cli {

void add_run_command(CLI::App& app);

}  // namespace ncsmac::cli
