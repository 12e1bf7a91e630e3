// Strict reading of one TOML table of a scenario file: every value is asked for by key,
// every key that nobody asked for is an error, and every error is a ConfigError that names
// the file, the dotted key and what is allowed.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "ncsmac/core/config_error.hpp"
#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

class TomlReader {
 public:
  // `path` is the dotted key of `table` in the file ("" for the top level).
  TomlReader(const toml::table& table, std::string file, std::string path);

  bool has(const std::string& key) const;
  std::optional<std::string> string(const std::string& key);
  std::optional<double> number(const std::string& key);
  std::optional<std::int64_t> integer(const std::string& key);
  std::optional<bool> boolean(const std::string& key);
  // An array of strings / of whole numbers / of numbers (may be empty).
  std::optional<std::vector<std::string>> strings(const std::string& key);
  std::optional<std::vector<std::int64_t>> integers(const std::string& key);
  std::optional<std::vector<double>> numbers(const std::string& key);
  // A matrix: a number (1×1), an array of equally long rows [[1, 0], [0, 1]], or a table
  // { diag = [d1, d2, ...] }.
  std::optional<Matrix> matrix(const std::string& key);
  // A sub-table, read strictly in turn.
  std::optional<TomlReader> table(const std::string& key);
  // The keys of this table in the order they appear in the file.
  std::vector<std::string> keys_in_file_order() const;

  // Marks `key` as known without reading it (for keys read by another reader).
  void accept(const std::string& key) { read_.insert(key); }

  // Throws for the first key that was not read, listing `allowed`.
  void finish(const std::vector<std::string>& allowed) const;

  ConfigError error(const std::string& key, const std::string& problem) const;
  const std::string& file() const { return file_; }
  std::string key_path(const std::string& key) const;

 private:
  const toml::node* find(const std::string& key);

  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

// Parses a TOML file; a syntax error becomes a ConfigError with line and column.
toml::table parse_toml_file(const std::string& file);
// The same for a file's text already read (a result store keeps it); `file` names it in errors.
toml::table parse_toml_text(std::string_view text, const std::string& file);

}  // namespace ncsmac
