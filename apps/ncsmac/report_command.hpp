// `ncsmac report DB [--json] [--csv points|repetitions|loops]`: the summary of a result store
// (docs/results-store.md): each point's KPIs with 99 % confidence intervals over its finished
// repetitions, or one of its tables as CSV.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>

#include "ncsmac/store/result_store.hpp"

namespace ncsmac::cli {

void add_report_command(CLI::App& app);

// The summary table (or JSON) of `store`; `ncsmac run` prints it after a sweep.
void print_store_report(store::ResultStore& store, bool json, std::ostream& out);

}  // namespace ncsmac::cli
