#include "process_report_json.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace ncsmac::cli {

nlohmann::json report_json(const testbed::ProcessReport& report) {
  nlohmann::json json;
  json["role"] = report.role;
  json["loop"] = report.loop;
  json["timings"] = nlohmann::json::object();
  for (const auto& [name, samples] : report.timings) json["timings"][name] = samples.samples();
  json["counters"] = report.counters;
  if (report.kpis) {
    const KpiMeans& k = *report.kpis;
    json["kpis"] = {{"mean_aoi", k.mean_aoi},
                    {"mean_mse", k.mean_mse},
                    {"mean_nmse", k.mean_nmse},
                    {"mean_estimation_error_sq", k.mean_estimation_error_sq},
                    {"mean_lqg_cost", k.mean_lqg_cost},
                    {"max_aoi", k.max_aoi}};
  }
  return json;
}

testbed::ProcessReport report_from_json(const nlohmann::json& json, const std::string& file) {
  try {
    testbed::ProcessReport report;
    report.role = json.at("role").get<std::string>();
    report.loop = json.at("loop").get<std::uint32_t>();
    for (const auto& [name, samples] : json.at("timings").items()) {
      testbed::TimingSamples& into = report.timings[name];
      for (const auto& ns : samples) into.add(ns.get<std::int64_t>());
    }
    for (const auto& [name, count] : json.at("counters").items())
      report.counters[name] = count.get<std::uint64_t>();
    if (json.contains("kpis")) {
      const nlohmann::json& k = json.at("kpis");
      // NaN (no step in the window) is written as null.
      const auto number = [&](const char* key) {
        return k.at(key).is_null() ? std::nan("") : k.at(key).get<double>();
      };
      report.kpis = KpiMeans{number("mean_aoi"),      number("mean_mse"),
                             number("mean_nmse"),     number("mean_estimation_error_sq"),
                             number("mean_lqg_cost"), k.at("max_aoi").get<Step>()};
    }
    return report;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a testbed process report: {}", file, e.what()));
  }
}

}  // namespace ncsmac::cli
