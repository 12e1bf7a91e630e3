// The sweep of a scenario file: `[sweep]` lists, for any scenario key, the values to run.
//
//   [sweep]
//   protocol.name = ["round_robin", "mef", "wifresh", "pmef"]
//   network.loops = { first = 2, last = 15 }      # whole numbers first..last (step = 1)
//   network.classes = [["easy"], ["easy", "hard"]] # a key whose value is an array: an array of them
//
// The points are the Cartesian product of the axes, in file order, the last axis varying
// fastest. Each point is a list of `key=value` assignments applied after the command line's
// `--set`s. `--set sweep.KEY=[...]` replaces an axis; `--set KEY=value` for a swept key pins it
// (the axis is dropped). Without `[sweep]` there is one point with no assignments.
#pragma once

#include <string>
#include <vector>

namespace ncsmac {

struct SweepParameter {
  std::string key;         // dotted
  std::string value_text;  // TOML text, as --set takes it ("\"mef\"", "15", "[1, 2]")
  std::string value_label; // as labels show it: strings without their quotes ("mef")
};

struct SweepPoint {
  std::size_t index = 0;
  // One per axis, in axis order.
  std::vector<SweepParameter> parameters;
  // "key=value key=value" with strings unquoted; "" for the single point of a file without
  // a sweep.
  std::string label;
  // The `--set` assignments of this point ("key=value" with the value as TOML text).
  std::vector<std::string> assignments() const;
};

struct SweepAxis {
  std::string key;
  std::vector<std::string> value_texts;   // TOML text of each value
  std::vector<std::string> value_labels;  // the same values as labels show them
};

struct Sweep {
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;
};

// Reads `[sweep]` of `file` after applying `overrides` (ConfigError naming the file and the
// key `sweep.…` for an axis that is not a non-empty array or a valid range).
Sweep load_sweep(const std::string& file, const std::vector<std::string>& overrides = {});
// The same for the file's text (as a result store keeps it); `file` names it in errors.
Sweep load_sweep_text(const std::string& text, const std::string& file,
                      const std::vector<std::string>& overrides = {});

}  // namespace ncsmac
