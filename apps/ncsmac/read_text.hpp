// A scenario file's whole text, for the result store's record of what was run (`run --db`,
// `testbed --db`).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac::cli {

inline std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, "", "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace ncsmac::cli
