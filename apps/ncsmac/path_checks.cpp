#include "path_checks.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

#include "command_exit.hpp"

namespace ncsmac::cli {
namespace {

namespace fs = std::filesystem;

// Every SQLite database starts with these 16 bytes (the file format's header string).
constexpr std::string_view kSqliteHeader{"SQLite format 3\0", 16};

[[noreturn]] void fail(const std::string& path, std::string_view option, const std::string& problem) {
  throw CommandExit{2, fmt::format("error: {}: {}: {}", path, option, problem)};
}

std::string_view kind_text(PathKind kind) {
  switch (kind) {
    case PathKind::scenario: return "a scenario file (TOML)";
    case PathKind::store: return "a result store (SQLite, made by ncsmac run --db)";
    case PathKind::trace: return "a trace file (CSV)";
    case PathKind::capture: return "a capture file (pcap)";
  }
  return "";
}

// The first bytes of a readable file (up to 4 KiB).
std::string head_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 4096> buffer{};
  in.read(buffer.data(), buffer.size());
  return std::string(buffer.data(), static_cast<std::size_t>(in.gcount()));
}

bool is_sqlite(const std::string& head) { return head.starts_with(kSqliteHeader); }
bool is_binary(const std::string& head) { return head.find('\0') != std::string::npos; }

// What the file at `path` is instead of `kind`, or "" when it may be one.
std::string wrong_kind(const std::string& path, PathKind kind) {
  const std::string head = head_of(path);
  switch (kind) {
    case PathKind::scenario:
      if (is_sqlite(head)) return "is an SQLite database (a result store?), not a scenario file; read a store with ncsmac report";
      if (is_binary(head)) return "is a binary file, not a scenario file (TOML text)";
      return "";
    case PathKind::store:
      if (head.empty() || is_sqlite(head)) return "";  // SQLite makes an empty file a new database
      if (fs::path(path).extension() == ".toml") return "is a TOML file (a scenario?), not a result store (SQLite)";
      return "is not an SQLite database (it does not start with SQLite's header), so not a result store";
    case PathKind::trace:
    case PathKind::capture: {
      const std::string_view what = kind == PathKind::trace ? "trace" : "capture";
      if (is_sqlite(head)) return fmt::format("is an SQLite database (a result store?); the {} would overwrite it", what);
      if (fs::path(path).extension() == ".toml") return fmt::format("is a scenario file (TOML); the {} would overwrite it", what);
      return "";
    }
  }
  return "";
}

}  // namespace

void check_input_path(const std::string& path, std::string_view option, PathKind kind) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) fail(path, option, "no such file");
  if (error) fail(path, option, fmt::format("cannot be examined: {}", error.message()));
  if (fs::is_directory(status)) {
    fail(path, option, fmt::format("is a directory, not {}", kind_text(kind)));
  }
  if (!fs::is_regular_file(status)) {
    fail(path, option, fmt::format("is not a regular file (a device, pipe or socket), not {}", kind_text(kind)));
  }
  if (access(path.c_str(), R_OK) != 0) fail(path, option, "cannot be read (permission denied)");
  if (kind == PathKind::store && fs::file_size(path, error) == 0) {
    fail(path, option, "is empty, not a result store (ncsmac run --db FILE writes one)");
  }
  if (const std::string problem = wrong_kind(path, kind); !problem.empty()) fail(path, option, problem);
}

void check_output_path(const std::string& path, std::string_view option, PathKind kind) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() != fs::file_type::not_found) {
    if (error) fail(path, option, fmt::format("cannot be examined: {}", error.message()));
    if (fs::is_directory(status)) fail(path, option, fmt::format("is a directory, not {}", kind_text(kind)));
    // A trace may go to a pipe or a terminal (/dev/stdout); a store needs a file.
    if (!fs::is_regular_file(status)) {
      if (kind == PathKind::trace) return;
      fail(path, option, fmt::format("is not a regular file (a device, pipe or socket), not {}", kind_text(kind)));
    }
    if (access(path.c_str(), R_OK | W_OK) != 0) fail(path, option, "cannot be read and written (permission denied)");
    if (const std::string problem = wrong_kind(path, kind); !problem.empty()) fail(path, option, problem);
    return;
  }
  // A new file: its folder must be a writable directory (a store's missing folders are
  // made, so the nearest existing one above it; a trace's must exist).
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  if (kind == PathKind::store) folder = nearest_existing_folder(path);
  const fs::file_status folder_status = fs::status(folder, error);
  if (folder_status.type() == fs::file_type::not_found) {
    fail(path, option, fmt::format("its folder {} does not exist", folder.string()));
  }
  if (!fs::is_directory(folder_status)) {
    fail(path, option, fmt::format("{} is not a folder, so nothing can be written below it", folder.string()));
  }
  if (access(folder.c_str(), W_OK | X_OK) != 0) {
    fail(path, option, fmt::format("its folder {} cannot be written (permission denied)", folder.string()));
  }
}

fs::path nearest_existing_folder(const std::string& path) {
  std::error_code error;
  fs::path folder = fs::absolute(path, error).parent_path();
  while (!fs::exists(folder, error) && folder.has_parent_path() && folder.parent_path() != folder) {
    folder = folder.parent_path();
  }
  return folder;
}

}  // namespace ncsmac::cli
