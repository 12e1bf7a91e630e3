#include "ncsmac/scenario/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace ncsmac {

TomlReader::TomlReader(const toml::table& table, std::string file, std::string path)
    : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

std::string TomlReader::key_path(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

ConfigError TomlReader::error(const std::string& key, const std::string& problem) const {
  return ConfigError(file_, key_path(key), problem);
}

bool TomlReader::has(const std::string& key) const { return table_->contains(key); }

const toml::node* TomlReader::find(const std::string& key) {
  read_.insert(key);
  return table_->get(key);
}

std::optional<std::string> TomlReader::string(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  if (const auto* value = node->as_string()) return value->get();
  throw error(key, "must be a string in double quotes");
}

std::optional<double> TomlReader::number(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  if (const auto* value = node->as_floating_point()) return value->get();
  if (const auto* value = node->as_integer()) return static_cast<double>(value->get());
  throw error(key, "must be a number");
}

std::optional<std::int64_t> TomlReader::integer(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  if (const auto* value = node->as_integer()) return value->get();
  throw error(key, "must be a whole number");
}

std::optional<bool> TomlReader::boolean(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  if (const auto* value = node->as_boolean()) return value->get();
  throw error(key, "must be true or false");
}

std::optional<std::vector<std::string>> TomlReader::strings(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) throw error(key, "must be an array of strings, e.g. [\"easy\", \"hard\"]");
  std::vector<std::string> values;
  for (const auto& entry : *array) {
    const auto* text = entry.as_string();
    if (text == nullptr) throw error(key, "must be an array of strings, e.g. [\"easy\", \"hard\"]");
    values.push_back(text->get());
  }
  return values;
}

std::optional<std::vector<std::int64_t>> TomlReader::integers(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) throw error(key, "must be an array of whole numbers, e.g. [1, 2]");
  std::vector<std::int64_t> values;
  for (const auto& entry : *array) {
    const auto* number = entry.as_integer();
    if (number == nullptr) throw error(key, "must be an array of whole numbers, e.g. [1, 2]");
    values.push_back(number->get());
  }
  return values;
}

namespace {

std::optional<double> as_number(const toml::node& node) {
  if (const auto* value = node.as_floating_point()) return value->get();
  if (const auto* value = node.as_integer()) return static_cast<double>(value->get());
  return std::nullopt;
}

}  // namespace

std::optional<std::vector<double>> TomlReader::numbers(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) throw error(key, "must be an array of numbers, e.g. [10, 20]");
  std::vector<double> values;
  for (const auto& entry : *array) {
    const std::optional<double> number = as_number(entry);
    if (!number) throw error(key, "must be an array of numbers, e.g. [10, 20]");
    values.push_back(*number);
  }
  return values;
}

std::optional<Matrix> TomlReader::matrix(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  constexpr const char* kAllowed =
      "a matrix is a number (1x1), an array of equally long rows such as [[1.0, 0.0], [0.0, "
      "1.0]], or { diag = [1.0, 2.0] }";
  if (const auto scalar = as_number(*node)) return Matrix::Constant(1, 1, *scalar);
  if (const auto* sub = node->as_table()) {
    TomlReader diagonal(*sub, file_, key_path(key));
    const toml::node* entries = diagonal.find("diag");
    diagonal.finish({"diag"});
    const auto* array = entries != nullptr ? entries->as_array() : nullptr;
    if (array == nullptr || array->empty()) throw error(key, kAllowed);
    Vector d(static_cast<Eigen::Index>(array->size()));
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto value = as_number(*array->get(i));
      if (!value) throw error(key + ".diag", fmt::format("entry {} is not a number", i + 1));
      d(static_cast<Eigen::Index>(i)) = *value;
    }
    return Matrix(d.asDiagonal());
  }
  const auto* rows = node->as_array();
  if (rows == nullptr || rows->empty()) throw error(key, kAllowed);
  Matrix result;
  for (std::size_t r = 0; r < rows->size(); ++r) {
    const auto* row = rows->get(r)->as_array();
    if (row == nullptr || row->empty()) {
      throw error(key, fmt::format("row {} is not a non-empty array; {}", r + 1, kAllowed));
    }
    if (r == 0) result.resize(static_cast<Eigen::Index>(rows->size()), static_cast<Eigen::Index>(row->size()));
    if (static_cast<Eigen::Index>(row->size()) != result.cols()) {
      throw error(key, fmt::format("row {} has {} entries, row 1 has {}; {}", r + 1, row->size(),
                                   result.cols(), kAllowed));
    }
    for (std::size_t c = 0; c < row->size(); ++c) {
      const auto value = as_number(*row->get(c));
      if (!value) throw error(key, fmt::format("entry ({}, {}) is not a number", r + 1, c + 1));
      result(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = *value;
    }
  }
  return result;
}

std::optional<TomlReader> TomlReader::table(const std::string& key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  if (const auto* sub = node->as_table()) return TomlReader(*sub, file_, key_path(key));
  throw error(key, "must be a table");
}

std::vector<std::string> TomlReader::keys_in_file_order() const {
  std::vector<std::pair<std::pair<unsigned, unsigned>, std::string>> keyed;
  for (const auto& [key, node] : *table_) {
    const auto& begin = node.source().begin;
    keyed.push_back({{begin.line, begin.column}, std::string(key.str())});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::string> keys;
  for (auto& entry : keyed) keys.push_back(std::move(entry.second));
  return keys;
}

void TomlReader::finish(const std::vector<std::string>& allowed) const {
  for (const auto& [key, node] : *table_) {
    const std::string name(key.str());
    if (read_.count(name) == 0) {
      throw error(name, fmt::format("unknown key; allowed here: {}", fmt::join(allowed, ", ")));
    }
  }
}

namespace {

ConfigError parse_failure(const toml::parse_error& e, const std::string& file) {
  const auto& where = e.source().begin;
  std::string problem(e.description());
  if (where.line > 0) {
    problem = fmt::format("line {}, column {}: {}", where.line, where.column, problem);
  }
  return ConfigError(file, "", problem);
}

}  // namespace

toml::table parse_toml_file(const std::string& file) {
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw parse_failure(e, file);
  }
}

toml::table parse_toml_text(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw parse_failure(e, file);
  }
}

}  // namespace ncsmac
