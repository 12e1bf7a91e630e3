// One KPI: its name, unit and meaning, and how to read its value from the record that holds
// it. The KPI lists built from it (control/kpi_means.hpp, sim/run_kpis.hpp) are the one
// definition of the KPIs: the result store's columns and its `kpis` table, the CLI's tables
// and JSON and, through that table, the Python tools follow them (docs/results-store.md).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <variant>

namespace ncsmac {

// A KPI is a real number (a mean, a share or a time; NaN where it is undefined) or a count.
template <typename Record>
using RealKpiReader = double (*)(const Record&);
template <typename Record>
using CountKpiReader = std::int64_t (*)(const Record&);

template <typename Record>
struct Kpi {
  std::string_view name;     // the store's column and the key in the CLI's JSON
  std::string_view unit;     // "1" for a ratio
  std::string_view meaning;  // one sentence for docs and the store's `kpis` table
  std::variant<RealKpiReader<Record>, CountKpiReader<Record>> read;

  constexpr bool is_count() const { return std::holds_alternative<CountKpiReader<Record>>(read); }
  // The value as a double, for means over repetitions (counts below 2^53 convert exactly).
  double number(const Record& record) const {
    return std::visit([&](auto reader) { return static_cast<double>(reader(record)); }, read);
  }
};

// The KPIs of `first` followed by those of `second`.
template <typename Record, std::size_t A, std::size_t B>
constexpr std::array<Kpi<Record>, A + B> joined(const std::array<Kpi<Record>, A>& first,
                                                const std::array<Kpi<Record>, B>& second) {
  std::array<Kpi<Record>, A + B> all{};
  std::copy(first.begin(), first.end(), all.begin());
  std::copy(second.begin(), second.end(), all.begin() + A);
  return all;
}

// The KPI called `name`; in a constant expression an unknown name does not compile.
template <typename Record, std::size_t N>
constexpr const Kpi<Record>& kpi_named(const std::array<Kpi<Record>, N>& kpis, std::string_view name) {
  for (const Kpi<Record>& kpi : kpis) {
    if (kpi.name == name) return kpi;
  }
  throw std::invalid_argument("no KPI of this name");
}

}  // namespace ncsmac
