#include "mac_block_config.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "ncsmac/control/loop_catalogue.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/mac/ranking_policy.hpp"

namespace ncsmac::radio {
namespace {

std::string allowed_keys() {
  std::string out;
  for (std::string_view key : kProtocolOptionKeys) {
    if (!out.empty()) out += ", ";
    out += key;
  }
  return out;
}

[[noreturn]] void bad_option(std::string_view key, std::string_view value,
                             std::string_view allowed) {
  throw std::invalid_argument(fmt::format("options: {}={}: {}", key, value, allowed));
}

double number(std::string_view key, std::string_view value) {
  double out = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), out);
  if (ec != std::errc{} || end != value.data() + value.size() || !std::isfinite(out)) {
    bad_option(key, value, "must be a finite number");
  }
  return out;
}

long long integer(std::string_view key, std::string_view value) {
  long long out = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), out);
  if (ec != std::errc{} || end != value.data() + value.size()) {
    bad_option(key, value, "must be a whole number");
  }
  return out;
}

DurationNs milliseconds(std::string_view key, std::string_view value) {
  return static_cast<DurationNs>(std::llround(number(key, value) * 1e6));
}

void apply(mac::ProtocolSpec& spec, std::string_view key, std::string_view value) {
  if (key == "policy") {
    spec.policy = std::string(value);
  } else if (key == "metric") {
    const auto metric = mac::parse_ranking_metric(value);
    if (!metric) bad_option(key, value, "must be nmse, mse or age");
    spec.metric = *metric;
  } else if (key == "access_probability") {
    spec.access_probability = number(key, value);
  } else if (key == "age_threshold") {
    const long long delta = integer(key, value);
    if (delta < 1 || delta > 100000) bad_option(key, value, "must be 1..100000 sampling periods");
    spec.age_threshold = static_cast<int>(delta);
  } else if (key == "stagger_initial_ages") {
    if (value != "true" && value != "false") bad_option(key, value, "must be true or false");
    spec.stagger_initial_ages = value == "true";
  } else if (key == "frame_length_slots") {
    const long long slots = integer(key, value);
    if (slots < 1 || slots > static_cast<long long>(mac::max_frame_length_slots)) {
      bad_option(key, value, "must be 1..1024");
    }
    spec.frame_length_slots = static_cast<std::uint16_t>(slots);
  } else if (key == "slot_ms") {
    spec.slot_duration = milliseconds(key, value);
  } else if (key == "poll_timeout_ms") {
    spec.poll_timeout = milliseconds(key, value);
  } else if (key == "reliability_window_ms") {
    spec.reliability_window = milliseconds(key, value);
  } else if (key == "queue") {
    if (value == "lcfs") {
      spec.queue = mac::QueueDiscipline::lcfs;
    } else if (value == "fcfs") {
      spec.queue = mac::QueueDiscipline::fcfs;
    } else {
      bad_option(key, value, "must be lcfs or fcfs");
    }
  } else {
    bad_option(key, value, "unknown key; allowed: " + allowed_keys());
  }
}

bool is_separator(char c) {
  return c == ' ' || c == ',' || c == '\t' || c == '\n';
}

}  // namespace

mac::ProtocolSpec parse_protocol_spec(const std::string& name, std::string_view options) {
  if (mac::find_protocol(name) == nullptr) {
    throw std::invalid_argument(fmt::format("protocol: unknown protocol \"{}\"; allowed: {}", name,
                                            mac::registered_protocol_names()));
  }
  mac::ProtocolSpec spec;
  spec.name = name;
  std::size_t at = 0;
  while (at < options.size()) {
    if (is_separator(options[at])) {
      ++at;
      continue;
    }
    std::size_t end = at;
    while (end < options.size() && !is_separator(options[end])) ++end;
    const std::string_view pair = options.substr(at, end - at);
    const std::size_t equals = pair.find('=');
    if (equals == std::string_view::npos || equals == 0 || equals + 1 == pair.size()) {
      throw std::invalid_argument(
          fmt::format("options: \"{}\" is not key=value; allowed keys: {}", pair, allowed_keys()));
    }
    apply(spec, pair.substr(0, equals), pair.substr(equals + 1));
    at = end;
  }
  return spec;
}

MacBlockConfig make_mac_block_config(const std::string& protocol, std::string_view options,
                                     int loop_count, double sample_period_ms, std::uint64_t seed,
                                     std::uint64_t repetition) {
  // The radios send frames in the wire format, whose loop ids are 16 bits.
  if (loop_count < 1 || loop_count > static_cast<int>(mac::wire_max_loop_id)) {
    throw std::invalid_argument(fmt::format(
        "loop_count: {} loops; allowed: 1..{} (the loop ids the wire format carries)", loop_count,
        mac::wire_max_loop_id));
  }
  if (!(sample_period_ms > 0.0) || !std::isfinite(sample_period_ms)) {
    throw std::invalid_argument(fmt::format(
        "sample_period_ms: {}; must be a positive number of milliseconds", sample_period_ms));
  }
  MacBlockConfig config;
  config.network.loop_count = static_cast<std::size_t>(loop_count);
  config.network.sample_period = static_cast<DurationNs>(std::llround(sample_period_ms * 1e6));
  config.seed = seed;
  config.repetition = repetition;
  // The factory decides the defaults once and checks every value (ModelError on protocol.KEY).
  config.protocol =
      mac::ProtocolFactory(parse_protocol_spec(protocol, options), config.network).spec();
  return config;
}

std::vector<std::unique_ptr<ErrorModel>> error_models_of(
    const std::vector<std::string>& loop_classes, std::size_t loop_count) {
  if (loop_classes.size() != 1 && loop_classes.size() != loop_count) {
    throw std::invalid_argument(fmt::format(
        "loop_classes: {} names for {} loops; give one name for all loops or one per loop",
        loop_classes.size(), loop_count));
  }
  std::vector<std::unique_ptr<ErrorModel>> models;
  for (std::size_t i = 0; i < loop_count; ++i) {
    const std::string& name = loop_classes.size() == 1 ? loop_classes[0] : loop_classes[i];
    try {
      const LoopClass loop_class = builtin_loop_class(name);
      models.push_back(
          std::make_unique<ErrorModel>(loop_class.system.A(), loop_class.system.sigma()));
    } catch (const std::out_of_range& e) {
      throw std::invalid_argument(fmt::format("loop_classes: loop {}: {}", i + 1, e.what()));
    }
  }
  return models;
}

}  // namespace ncsmac::radio
