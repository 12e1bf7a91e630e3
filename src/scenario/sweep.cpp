#include "ncsmac/scenario/sweep.hpp"

#include <algorithm>
#include <cstdint>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/toml_override.hpp"
#include "ncsmac/scenario/toml_reader.hpp"

namespace ncsmac {
namespace {

constexpr std::size_t kMaxPoints = 100000;

std::string unquoted(const toml::node& value) {
  if (const auto* text = value.as_string()) return text->get();
  return toml_value_text(value);
}

// { first = a, last = b [, step = s] } with whole numbers.
bool read_range(const toml::table& range, const std::string& file, const std::string& key,
                SweepAxis& axis) {
  const auto first = range["first"].value<std::int64_t>();
  const auto last = range["last"].value<std::int64_t>();
  if (!first && !last) return false;  // not a range: a nested table of axes
  const auto step = range["step"].value_or<std::int64_t>(1);
  for (const auto& [name, node] : range) {
    const std::string part(name.str());
    if (part != "first" && part != "last" && part != "step") {
      throw ConfigError(file, key + "." + part, "unknown key in a range; allowed: first, last, step");
    }
    if (!node.is_integer()) throw ConfigError(file, key + "." + part, "must be a whole number");
  }
  if (!first || !last) throw ConfigError(file, key, "a range needs both first and last");
  if (step < 1) throw ConfigError(file, key + ".step", "must be >= 1");
  if (*last < *first) throw ConfigError(file, key + ".last", "must be >= first");
  if (static_cast<std::uint64_t>(*last - *first) / static_cast<std::uint64_t>(step) >= kMaxPoints) {
    throw ConfigError(file, key, fmt::format("a range of more than {} values", kMaxPoints));
  }
  for (std::int64_t v = *first; v <= *last; v += step) axis.value_texts.push_back(std::to_string(v));
  axis.value_labels = axis.value_texts;
  return true;
}

void collect_axes(const toml::table& table, const std::string& file, const std::string& prefix,
                  std::vector<SweepAxis>& axes) {
  // toml++ iterates a table by key; axes go in the order they were written (a --set axis,
  // which has no place in the file, after the file's).
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (const auto& [name, node] : table) entries.emplace_back(std::string(name.str()), &node);
  const auto position = [](const toml::node* node) {
    const toml::source_position begin = node->source().begin;
    return begin.line == 0 ? std::pair<std::uint32_t, std::uint32_t>{UINT32_MAX, 0}
                           : std::pair<std::uint32_t, std::uint32_t>{begin.line, begin.column};
  };
  std::stable_sort(entries.begin(), entries.end(),
                   [&](const auto& a, const auto& b) { return position(a.second) < position(b.second); });
  for (const auto& [name, node_pointer] : entries) {
    const toml::node& node = *node_pointer;
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const std::string dotted = "sweep." + key;
    SweepAxis axis{key, {}, {}};
    if (const auto* array = node.as_array()) {
      if (array->empty()) throw ConfigError(file, dotted, "an empty sweep axis; give at least one value");
      for (const toml::node& value : *array) {
        axis.value_texts.push_back(toml_value_text(value));
        axis.value_labels.push_back(unquoted(value));
      }
    } else if (const auto* sub = node.as_table()) {
      if (!read_range(*sub, file, dotted, axis)) {
        collect_axes(*sub, file, key, axes);
        continue;
      }
    } else {
      throw ConfigError(file, dotted,
                        "a sweep axis is an array of values, e.g. [2, 3, 4], or a range "
                        "{ first = 2, last = 15 }");
    }
    axes.push_back(std::move(axis));
  }
}

}  // namespace

std::vector<std::string> SweepPoint::assignments() const {
  std::vector<std::string> result;
  for (const SweepParameter& p : parameters) result.push_back(p.key + "=" + p.value_text);
  return result;
}

namespace {

Sweep sweep_of(toml::table root, const std::string& file, const std::vector<std::string>& overrides) {
  std::vector<std::string> pinned;
  for (const std::string& assignment : overrides) {
    apply_override(root, assignment);
    const std::string key = parse_assignment(assignment).key;
    if (key.rfind("sweep.", 0) != 0) pinned.push_back(key);
  }
  Sweep sweep;
  if (const toml::node* node = root.get("sweep")) {
    const auto* table = node->as_table();
    if (table == nullptr) throw ConfigError(file, "sweep", "must be a table of axes, e.g. [sweep] network.loops = [2, 3]");
    collect_axes(*table, file, "", sweep.axes);
  }
  std::erase_if(sweep.axes, [&](const SweepAxis& axis) {
    return std::find(pinned.begin(), pinned.end(), axis.key) != pinned.end();
  });
  std::size_t count = 1;
  for (const SweepAxis& axis : sweep.axes) {
    count *= axis.value_texts.size();
    if (count > kMaxPoints) throw ConfigError(file, "sweep", fmt::format("more than {} points", kMaxPoints));
  }
  for (std::size_t index = 0; index < count; ++index) {
    SweepPoint point;
    point.index = index;
    std::size_t rest = index;
    std::vector<std::size_t> choice(sweep.axes.size());
    for (std::size_t a = sweep.axes.size(); a-- > 0;) {
      choice[a] = rest % sweep.axes[a].value_texts.size();
      rest /= sweep.axes[a].value_texts.size();
    }
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      const SweepAxis& axis = sweep.axes[a];
      point.parameters.push_back({axis.key, axis.value_texts[choice[a]], axis.value_labels[choice[a]]});
      point.label += fmt::format("{}{}={}", a ? " " : "", axis.key, axis.value_labels[choice[a]]);
    }
    sweep.points.push_back(std::move(point));
  }
  return sweep;
}

}  // namespace

Sweep load_sweep(const std::string& file, const std::vector<std::string>& overrides) {
  return sweep_of(parse_toml_file(file), file, overrides);
}

Sweep load_sweep_text(const std::string& text, const std::string& file,
                      const std::vector<std::string>& overrides) {
  return sweep_of(parse_toml_text(text, file), file, overrides);
}

}  // namespace ncsmac
