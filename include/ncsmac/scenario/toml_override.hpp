// `--set dotted.key=value`: one assignment applied to a parsed scenario before it is read.
// The value is parsed as TOML (`15`, `[1, 2]`, `"mef"`, `{ first = 2, last = 15 }`); a bare
// word that is not TOML counts as a string (`protocol.name=mef`). Missing tables on the path
// are created.
#pragma once

#include <string>
#include <toml++/toml.h>

namespace ncsmac {

struct TomlAssignment {
  std::string key;  // dotted
  std::string value_text;
};

// Splits "key=value"; throws ConfigError("--set", ...) without '=' or with an empty key.
TomlAssignment parse_assignment(const std::string& assignment);

// Applies "key=value" to `root`; throws ConfigError("--set", key, ...) when a part of the
// path is not a table.
void apply_override(toml::table& root, const std::string& assignment);

// The TOML text of a value, as an assignment would write it (strings quoted).
std::string toml_value_text(const toml::node& value);

}  // namespace ncsmac
