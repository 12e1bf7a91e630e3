#include "ncsmac/sim/protocol_spec.hpp"

#include <array>
#include <utility>

namespace ncsmac::sim {
namespace {

constexpr std::array<std::pair<ProtocolName, std::string_view>, 7> kProtocolNames = {{
    {ProtocolName::aloha, "aloha"},
    {ProtocolName::slotted_aloha, "slotted_aloha"},
    {ProtocolName::adra, "adra"},
    {ProtocolName::round_robin, "round_robin"},
    {ProtocolName::mef, "mef"},
    {ProtocolName::wifresh, "wifresh"},
    {ProtocolName::pmef, "pmef"},
}};

constexpr std::array<std::pair<ErrorMetric, std::string_view>, 3> kMetricNames = {{
    {ErrorMetric::nmse, "nmse"},
    {ErrorMetric::mse, "mse"},
    {ErrorMetric::age, "age"},
}};

}  // namespace

std::string_view to_string(ProtocolName name) {
  for (const auto& [value, text] : kProtocolNames) {
    if (value == name) return text;
  }
  return "unknown";
}

std::optional<ProtocolName> parse_protocol_name(std::string_view text) {
  for (const auto& [value, name] : kProtocolNames) {
    if (name == text) return value;
  }
  return std::nullopt;
}

std::string_view to_string(ErrorMetric metric) {
  for (const auto& [value, text] : kMetricNames) {
    if (value == metric) return text;
  }
  return "unknown";
}

std::optional<ErrorMetric> parse_error_metric(std::string_view text) {
  for (const auto& [value, name] : kMetricNames) {
    if (name == text) return value;
  }
  return std::nullopt;
}

}  // namespace ncsmac::sim
