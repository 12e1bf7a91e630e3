#include "ncsmac/core/config_error.hpp"

#include <fmt/format.h>

namespace ncsmac {

ConfigError::ConfigError(std::string file, std::string key, std::string problem)
    : std::runtime_error(fmt::format("{}: {}: {}", file, key.empty() ? "(top level)" : key,
                                     problem)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

ModelError::ModelError(std::string field, const std::string& problem)
    : std::invalid_argument(fmt::format("{}: {}", field, problem)), field_(std::move(field)) {}

}  // namespace ncsmac
