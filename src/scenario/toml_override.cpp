#include "ncsmac/scenario/toml_override.hpp"

#include <fmt/format.h>
#include <sstream>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

TomlAssignment parse_assignment(const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ConfigError("--set", assignment, "expected key=value, e.g. protocol.name=wifresh");
  }
  return TomlAssignment{assignment.substr(0, equals), assignment.substr(equals + 1)};
}

void apply_override(toml::table& root, const std::string& assignment) {
  const TomlAssignment parts = parse_assignment(assignment);
  const std::string& key = parts.key;
  toml::table* table = &root;
  std::size_t begin = 0;
  for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.', begin)) {
    const std::string part = key.substr(begin, dot - begin);
    auto* child = table->get(part);
    if (child == nullptr) {
      table->insert(part, toml::table{});
      child = table->get(part);
    }
    table = child->as_table();
    if (table == nullptr) throw ConfigError("--set", key, fmt::format("{} is not a table", part));
    begin = dot + 1;
  }
  const std::string leaf = key.substr(begin);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + parts.value_text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"value", parts.value_text}};  // a bare word: a string
  }
  table->insert_or_assign(leaf, *parsed.get("value"));
}

std::string toml_value_text(const toml::node& value) {
  std::ostringstream text;
  value.visit([&](const auto& v) { text << toml::toml_formatter(v, toml::format_flags::none); });
  return text.str();
}

}  // namespace ncsmac
