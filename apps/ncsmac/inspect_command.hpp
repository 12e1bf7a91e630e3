// `ncsmac inspect FILE.toml [--json]`: the discrete matrices, Riccati solution P, LQR gain L,
// spectral radii and MSE/nMSE for Δ = 1..max_age of every loop class in a scenario file.
#pragma once

#include <CLI/CLI.hpp>

namespace ncsmac::cli {

void add_inspect_command(CLI::App& app);

}  // namespace ncsmac::cli
