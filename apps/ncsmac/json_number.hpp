// A double as JSON: finite values as numbers, NaN as null, ±inf as the strings "inf" and
// "-inf" (JSON has no infinities; a diverged run's LQG cost is +inf). Shared by `run --json`
// and `report --json`.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace ncsmac::cli {

inline nlohmann::json number_json(double value) {
  if (std::isfinite(value)) return value;
  if (std::isnan(value)) return nullptr;
  return value > 0 ? "inf" : "-inf";
}

}  // namespace ncsmac::cli
