#include "protocols_command.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/mac/protocol_registry.hpp"

namespace ncsmac::cli {
namespace {

// Whether protocol.metric applies: the protocol's policy ranks by a metric.
bool ranks_by_metric(const mac::ProtocolInfo& protocol) {
  const mac::PolicyInfo* policy = mac::find_policy(protocol.policy);
  return policy != nullptr && policy->ranks_by_metric;
}

void print_text(std::ostream& out) {
  for (const mac::ProtocolInfo& p : mac::registered_protocols()) {
    out << fmt::format("{:<14}{:<9}{}{}\n", p.name, p.label, mac::name(p.mechanism),
                       p.policy.empty() ? "" : fmt::format(", policy {}", p.policy));
    out << fmt::format("  {}\n", p.description);
    if (ranks_by_metric(p)) out << "  protocol.metric: nmse (default), mse or age\n";
    out << fmt::format("  defaults: {}\n", p.defaults);
  }
}

void print_json(std::ostream& out) {
  nlohmann::json protocols = nlohmann::json::array();
  for (const mac::ProtocolInfo& p : mac::registered_protocols()) {
    protocols.push_back({{"name", p.name},
                         {"label", p.label},
                         {"mechanism", mac::name(p.mechanism)},
                         {"scheduled", mac::is_scheduled(p.mechanism)},
                         {"policy", p.policy},
                         {"ranks_by_metric", ranks_by_metric(p)},
                         {"description", p.description},
                         {"defaults", p.defaults}});
  }
  out << nlohmann::json{{"protocols", protocols}}.dump(2) << '\n';
}

}  // namespace

void add_protocols_command(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand("protocols", "List the MAC protocols a scenario can name");
  command->add_flag("--json", *json, "Print JSON instead of text");
  command->callback([json] {
    if (*json) {
      print_json(std::cout);
    } else {
      print_text(std::cout);
    }
  });
}

}  // namespace ncsmac::cli
