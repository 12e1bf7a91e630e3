// The error every bad input ends in: it names the file, the key (a dotted path such as
// loop_class.easy.A) and what is allowed, so that the user can fix the input in one go.
#pragma once

#include <stdexcept>
#include <string>

namespace ncsmac {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string key_;
  std::string problem_;
};

// A model that fails validation (wrong dimensions, asymmetric or indefinite covariance, NaN,
// an unstabilisable pair, ...). `field` names the offending matrix, e.g. "sigma".
class ModelError : public std::invalid_argument {
 public:
  ModelError(std::string field, const std::string& problem);
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace ncsmac
