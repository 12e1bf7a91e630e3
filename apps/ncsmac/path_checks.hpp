// Checks of the paths a command is given (the scenario, --db, --trace, report's store) before
// anything reads or writes them, so that a directory, a missing or unreadable file or a file
// of the wrong kind gets its own message naming the path and the option instead of whatever
// the parser or SQLite makes of it. Each throws CommandExit{2, "error: PATH: OPTION: ..."}.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace ncsmac::cli {

enum class PathKind {
  scenario,  // a TOML text file
  store,     // an SQLite result store
  trace,     // a CSV file ncsmac writes
  capture,   // a pcap file the testbed's air writes
};

// `path` must be an existing, readable regular file of `kind`.
void check_input_path(const std::string& path, std::string_view option, PathKind kind);

// `path` is written: it must not be a directory or a file of another kind, and its folder
// must exist (a store's folder may also be made) and be writable. An existing store must be
// an SQLite file.
void check_output_path(const std::string& path, std::string_view option, PathKind kind);

// The folder a new file at `path` goes into, or the nearest one above it that exists (a
// store's missing folders are made).
std::filesystem::path nearest_existing_folder(const std::string& path);

}  // namespace ncsmac::cli
