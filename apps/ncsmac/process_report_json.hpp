// A testbed process's report (testbed/process_report.hpp) as the JSON file it writes for the
// orchestrator when it ends: {"role", "loop", "timings": {name: [ns...]}, "counters": {name:
// n}, "kpis": {mean_aoi, ...} (controllers)}.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "ncsmac/testbed/process_report.hpp"

namespace ncsmac::cli {

nlohmann::json report_json(const testbed::ProcessReport& report);
// std::runtime_error naming `file` and the missing or mistyped member.
testbed::ProcessReport report_from_json(const nlohmann::json& json, const std::string& file);

}  // namespace ncsmac::cli
