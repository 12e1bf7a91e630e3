#include "ncsmac/scenario/run_scenario.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ncsmac/control/lqr.hpp"
#include "ncsmac/control/zero_order_hold.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/scenario/run_limits.hpp"
#include "ncsmac/scenario/toml_override.hpp"
#include "ncsmac/scenario/toml_reader.hpp"
#include "ncsmac/sim/loop_timing.hpp"
#include "ncsmac/sim/presets.hpp"

namespace ncsmac {
namespace {

const std::vector<std::string> kTopLevelKeys = {"scenario", "loop_class", "network", "protocol",
                                                "timing",   "medium",     "run",     "sweep"};
const std::vector<std::string> kNetworkKeys = {"classes", "loops", "loop", "links", "link",
                                               "sample_periods_ms"};
// The simulator's network size: a memory bound (bench/README.md, "N up to 10^5 loops": a few
// KiB per loop), not an id width; the testbed takes 1..mac::wire_max_loop_id of them.
constexpr std::int64_t kMaxLoops = 1'000'000;
const std::vector<std::string> kLoopOverrideKeys = {"class", "rx_power_dbm", "loss_probability",
                                                    "gilbert_elliott", "sample_period_ms"};
const std::vector<std::string> kLinkClassKeys = {"rx_power_dbm", "loss_probability",
                                                 "gilbert_elliott"};
const std::vector<std::string> kProtocolKeys = {
    "name",          "metric",   "access_probability", "age_threshold", "stagger_initial_ages",
    "frame_length_slots", "slot_ms", "poll_timeout_ms", "reliability_window_ms", "queue",
    "policy"};
const std::vector<std::string> kTimingKeys = {"sample_period_ms", "phases", "processing_delay_ms",
                                              "processing_jitter_ms"};
const std::vector<std::string> kMediumKeys = {
    "preset",        "bit_rate_bps",       "preamble_us",     "turnaround_us",
    "capture",       "capture_threshold_db", "capture_window_us", "loss_probability", "rx_power_dbm",
    "rx_power_spread_db", "data_airtime_ms", "control_airtime_ms", "gilbert_elliott"};
const std::vector<std::string> kGilbertElliottKeys = {"mean_good_s", "mean_bad_s", "loss_good",
                                                      "loss_bad"};
const std::vector<std::string> kRunKeys = {"duration_s", "evaluation_first_step",
                                           "evaluation_last_step", "repetitions", "seed",
                                           "threads", "trace_loops", "trace_first_step",
                                           "trace_last_step", "divergence_threshold"};

DurationNs from_ms(double ms) { return static_cast<DurationNs>(std::llround(ms * 1e6)); }
DurationNs from_us(double us) { return static_cast<DurationNs>(std::llround(us * 1e3)); }

double probability(TomlReader& reader, const std::string& key, double fallback) {
  const double p = reader.number(key).value_or(fallback);
  if (!(p >= 0.0 && p <= 1.0)) throw reader.error(key, "must be a probability in [0, 1]");
  return p;
}

double positive(TomlReader& reader, const std::string& key, double fallback, const char* unit) {
  const double v = reader.number(key).value_or(fallback);
  if (!(std::isfinite(v) && v > 0.0)) throw reader.error(key, fmt::format("must be > 0 ({})", unit));
  return v;
}

double non_negative(TomlReader& reader, const std::string& key, double fallback, const char* unit) {
  const double v = reader.number(key).value_or(fallback);
  if (!(std::isfinite(v) && v >= 0.0)) throw reader.error(key, fmt::format("must be >= 0 ({})", unit));
  return v;
}

medium::GilbertElliott read_gilbert_elliott(TomlReader& ge) {
  medium::GilbertElliott model;
  model.mean_good_s = positive(ge, "mean_good_s", model.mean_good_s, "seconds");
  model.mean_bad_s = positive(ge, "mean_bad_s", model.mean_bad_s, "seconds");
  model.loss_good = probability(ge, "loss_good", model.loss_good);
  model.loss_bad = probability(ge, "loss_bad", model.loss_bad);
  ge.finish(kGilbertElliottKeys);
  return model;
}

// The uplink keys of a link class or of one loop, each left unset where the table has none.
RunScenario::LoopOverride read_uplink(TomlReader& table, std::size_t loop) {
  RunScenario::LoopOverride link{loop, table.number("rx_power_dbm"), std::nullopt, std::nullopt};
  if (table.has("loss_probability")) {
    link.loss_probability = probability(table, "loss_probability", 0.0);
  }
  if (link.rx_power_dbm && !std::isfinite(*link.rx_power_dbm)) {
    throw table.error("rx_power_dbm", "must be finite (dBm)");
  }
  if (auto ge = table.table("gilbert_elliott")) link.gilbert_elliott = read_gilbert_elliott(*ge);
  return link;
}

bool sets_anything(const RunScenario::LoopOverride& link) {
  return link.rx_power_dbm || link.loss_probability || link.gilbert_elliott;
}

// `over`'s keys replace `base`'s where set.
RunScenario::LoopOverride merged(RunScenario::LoopOverride base,
                                 const RunScenario::LoopOverride& over) {
  if (over.rx_power_dbm) base.rx_power_dbm = over.rx_power_dbm;
  if (over.loss_probability) base.loss_probability = over.loss_probability;
  if (over.gilbert_elliott) base.gilbert_elliott = over.gilbert_elliott;
  return base;
}

// [network] links = ["lossy", "clean"] cycled over the loops as `classes` is, each name a
// [network.link.NAME] table of uplink keys; one override per loop that a class changes.
std::vector<RunScenario::LoopOverride> read_link_pattern(TomlReader& network, std::size_t loops) {
  std::vector<std::pair<std::string, RunScenario::LoopOverride>> classes;
  std::vector<std::string> defined;
  if (auto link = network.table("link")) {
    for (const std::string& name : link->keys_in_file_order()) {
      auto one = link->table(name);
      if (!one) throw link->error(name, "must be a table of uplink keys, e.g. [network.link.lossy]");
      classes.emplace_back(name, read_uplink(*one, 0));
      one->finish(kLinkClassKeys);
      defined.push_back(name);
    }
  }
  const auto pattern = network.strings("links");
  if (!pattern) {
    if (!classes.empty()) {
      throw network.error("link", fmt::format("link classes ({}) are defined but network.links "
                                              "names none of them",
                                              fmt::join(defined, ", ")));
    }
    return {};
  }
  if (pattern->empty()) throw network.error("links", "must name at least one link class");
  for (const std::string& name : *pattern) {
    if (std::find(defined.begin(), defined.end(), name) == defined.end()) {
      const std::string known =
          defined.empty() ? "none" : fmt::format("{}", fmt::join(defined, ", "));
      throw network.error("links", fmt::format("\"{}\" is not a link class of this file "
                                               "([network.link.NAME]); defined: {}",
                                               name, known));
    }
  }
  std::vector<RunScenario::LoopOverride> links;
  for (std::size_t i = 0; i < loops; ++i) {
    const std::string& name = (*pattern)[i % pattern->size()];
    const auto found = std::find_if(classes.begin(), classes.end(),
                                    [&](const auto& c) { return c.first == name; });
    RunScenario::LoopOverride link = found->second;
    link.loop = i + 1;
    if (sets_anything(link)) links.push_back(link);
  }
  return links;
}

// A loop's own sampling period as the file gives it ([network] sample_periods_ms cycled over
// the loops, then [network.loop.K] sample_period_ms), with the key that gave it.
struct PeriodSetting {
  double ms = 0;
  std::string key;
};

// Returns each loop's period setting (index loop − 1), nullopt where the file gives none.
std::vector<std::optional<PeriodSetting>> read_network(TomlReader& top, RunScenario& scenario) {
  auto network = top.table("network");
  if (!network) {
    throw top.error("network", "is required, e.g. [network] classes = [\"easy\", \"mid\"], loops = 15");
  }
  std::vector<std::string> defined;
  for (const LoopClass& c : scenario.file.loop_classes) defined.push_back(c.name);
  const std::vector<std::string> pattern = network->strings("classes").value_or(defined);
  if (pattern.empty()) throw network->error("classes", "must name at least one loop class");
  for (const std::string& name : pattern) {
    if (std::find(defined.begin(), defined.end(), name) == defined.end()) {
      throw network->error("classes", fmt::format("\"{}\" is not a loop class of this file; "
                                                  "defined: {}", name, fmt::join(defined, ", ")));
    }
  }
  const std::int64_t loops =
      network->integer("loops").value_or(static_cast<std::int64_t>(pattern.size()));
  if (loops < 1 || loops > kMaxLoops) {
    throw network->error("loops", fmt::format("must be a whole number 1..{}", kMaxLoops));
  }
  for (std::int64_t i = 0; i < loops; ++i) {
    scenario.loop_classes.push_back(pattern[static_cast<std::size_t>(i) % pattern.size()]);
  }
  scenario.link_overrides = read_link_pattern(*network, static_cast<std::size_t>(loops));
  std::vector<std::optional<PeriodSetting>> periods(static_cast<std::size_t>(loops));
  if (const auto cycle = network->numbers("sample_periods_ms")) {
    if (cycle->empty()) throw network->error("sample_periods_ms", "must name at least one period (ms)");
    for (const double ms : *cycle) {
      if (!(std::isfinite(ms) && ms > 0.0)) {
        throw network->error("sample_periods_ms", fmt::format("{:g} is not a period > 0 (milliseconds)", ms));
      }
    }
    for (std::size_t i = 0; i < periods.size(); ++i) {
      periods[i] = PeriodSetting{(*cycle)[i % cycle->size()], "network.sample_periods_ms"};
    }
  }
  // [network.loop.K]: loop K's own class or uplink (node K → gateway), over its link class.
  if (auto per_loop = network->table("loop")) {
    for (const std::string& key : per_loop->keys_in_file_order()) {
      std::int64_t k = 0;
      const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), k);
      if (ec != std::errc() || end != key.data() + key.size() || k < 1 || k > loops) {
        throw per_loop->error(key, fmt::format("must be a loop number 1..{}, e.g. [network.loop.3]", loops));
      }
      auto one = per_loop->table(key);
      if (!one) continue;
      if (const auto name = one->string("class")) {
        if (std::find(defined.begin(), defined.end(), *name) == defined.end()) {
          throw one->error("class", fmt::format("\"{}\" is not a loop class of this file; defined: {}", *name,
                                                fmt::join(defined, ", ")));
        }
        scenario.loop_classes[static_cast<std::size_t>(k - 1)] = *name;
      }
      if (one->has("sample_period_ms")) {
        periods[static_cast<std::size_t>(k - 1)] =
            PeriodSetting{positive(*one, "sample_period_ms", 0.0, "milliseconds"),
                          fmt::format("network.loop.{}.sample_period_ms", k)};
      }
      const RunScenario::LoopOverride own = read_uplink(*one, static_cast<std::size_t>(k));
      one->finish(kLoopOverrideKeys);
      if (!sets_anything(own)) continue;
      auto& overrides = scenario.link_overrides;
      const auto of_class = std::find_if(overrides.begin(), overrides.end(), [&](const auto& o) {
        return o.loop == own.loop;
      });
      if (of_class == overrides.end()) {
        overrides.push_back(own);
      } else {
        *of_class = merged(*of_class, own);
      }
    }
  }
  network->finish(kNetworkKeys);
  return periods;
}

void read_protocol(TomlReader& top, mac::ProtocolSpec& protocol) {
  auto proto = top.table("protocol");
  if (!proto) throw top.error("protocol", "is required, e.g. [protocol] name = \"pmef\"");
  const auto name = proto->string("name");
  const std::string allowed = "allowed: " + mac::registered_protocol_names();
  if (!name) throw proto->error("name", fmt::format("is required; {}", allowed));
  if (mac::find_protocol(*name) == nullptr) {
    throw proto->error("name", fmt::format("unknown protocol \"{}\"; {}", *name, allowed));
  }
  protocol.name = *name;
  // Checked against the policy registry by the protocol factory (mac/protocol_factory.hpp).
  if (const auto policy = proto->string("policy")) protocol.policy = *policy;
  if (const auto metric = proto->string("metric")) {
    const auto m = mac::parse_ranking_metric(*metric);
    if (!m) {
      throw proto->error("metric", fmt::format("unknown metric \"{}\"; allowed: {}", *metric,
                                               mac::ranking_metric_names()));
    }
    protocol.metric = *m;
  }
  if (proto->has("access_probability")) {
    const double p = probability(*proto, "access_probability", 0.0);
    if (p <= 0.0) throw proto->error("access_probability", "must be in (0, 1]");
    protocol.access_probability = p;
  }
  if (const auto delta = proto->integer("age_threshold")) {
    if (*delta < 1 || *delta > 100000) {
      throw proto->error("age_threshold", "must be a whole number of sampling periods >= 1");
    }
    protocol.age_threshold = static_cast<int>(*delta);
  }
  protocol.stagger_initial_ages = proto->boolean("stagger_initial_ages").value_or(true);
  const auto frame = proto->integer("frame_length_slots").value_or(protocol.frame_length_slots);
  if (frame < 1 || frame > 1024) throw proto->error("frame_length_slots", "must be 1..1024");
  protocol.frame_length_slots = static_cast<std::uint16_t>(frame);
  protocol.slot_duration = from_ms(positive(*proto, "slot_ms", 10.0, "milliseconds"));
  protocol.poll_timeout = from_ms(positive(*proto, "poll_timeout_ms", 12.0, "milliseconds"));
  protocol.reliability_window =
      from_ms(positive(*proto, "reliability_window_ms", 500.0, "milliseconds"));
  if (const auto queue = proto->string("queue")) {
    if (*queue == "lcfs") {
      protocol.queue = mac::QueueDiscipline::lcfs;
    } else if (*queue == "fcfs") {
      protocol.queue = mac::QueueDiscipline::fcfs;
    } else {
      throw proto->error("queue", "must be \"lcfs\" or \"fcfs\"");
    }
  }
  proto->finish(kProtocolKeys);
}

// Returns the medium preset's name.
std::string read_timing_and_medium(TomlReader& top, const mac::ProtocolSpec& protocol,
                                   sim::SimulationConfig& sim) {
  auto timing = top.table("timing");
  if (timing) sim.sample_period = from_ms(positive(*timing, "sample_period_ms", 10.0, "milliseconds"));

  auto medium = top.table("medium");
  const std::string preset = medium ? medium->string("preset").value_or("lab") : "lab";
  if (!sim::apply_preset(preset, protocol, sim)) {
    throw (medium ? medium->error("preset", fmt::format("unknown preset \"{}\"; allowed: {}", preset,
                                                         fmt::join(sim::preset_names(), ", ")))
                  : top.error("medium", "unknown preset"));
  }
  if (medium) {
    medium::MediumConfig& m = sim.medium;
    m.bit_rate_bps = positive(*medium, "bit_rate_bps", m.bit_rate_bps, "bits per second");
    m.preamble_ns = from_us(non_negative(*medium, "preamble_us", static_cast<double>(m.preamble_ns) / 1e3, "microseconds"));
    m.turnaround_ns = from_us(non_negative(*medium, "turnaround_us", static_cast<double>(m.turnaround_ns) / 1e3, "microseconds"));
    m.capture_enabled = medium->boolean("capture").value_or(m.capture_enabled);
    m.capture_threshold_db = non_negative(*medium, "capture_threshold_db", m.capture_threshold_db, "dB");
    if (medium->has("capture_window_us")) m.capture_window_ns = from_us(non_negative(*medium, "capture_window_us", 0.0, "microseconds"));
    m.default_link.loss_probability = probability(*medium, "loss_probability", m.default_link.loss_probability);
    m.default_link.rx_power_dbm = medium->number("rx_power_dbm").value_or(m.default_link.rx_power_dbm);
    sim.rx_power_spread_db = non_negative(*medium, "rx_power_spread_db", sim.rx_power_spread_db, "dB");
    if (medium->has("data_airtime_ms")) sim.data_airtime = from_ms(positive(*medium, "data_airtime_ms", 1.0, "milliseconds"));
    if (medium->has("control_airtime_ms")) sim.control_airtime = from_ms(positive(*medium, "control_airtime_ms", 1.0, "milliseconds"));
    if (auto ge = medium->table("gilbert_elliott")) {
      m.default_link.gilbert_elliott = read_gilbert_elliott(*ge);
    }
    medium->finish(kMediumKeys);
  }
  // Timing after the preset, so that explicit values win.
  if (timing) {
    if (const auto phases = timing->string("phases")) {
      if (*phases == "random") {
        sim.phases = sim::PhaseMode::random;
      } else if (*phases == "aligned") {
        sim.phases = sim::PhaseMode::aligned;
      } else {
        throw timing->error("phases", "must be \"random\" or \"aligned\"");
      }
    }
    if (timing->has("processing_delay_ms")) {
      sim.processing_delay = from_ms(non_negative(*timing, "processing_delay_ms", 0.0, "milliseconds"));
    }
    if (timing->has("processing_jitter_ms")) {
      sim.processing_jitter = from_ms(non_negative(*timing, "processing_jitter_ms", 0.0, "milliseconds"));
    }
    timing->finish(kTimingKeys);
  }
  return preset;
}

void read_run(TomlReader& top, RunScenario& scenario) {
  sim::SimulationConfig& sim = scenario.simulation;
  auto run = top.table("run");
  const double duration_s = run ? positive(*run, "duration_s", 30.0, "seconds") : 30.0;
  const double steps = std::round(duration_s * 1e9 / static_cast<double>(sim.sample_period));
  const std::size_t loops = scenario.loop_classes.size();
  if (loop_steps(loops, steps) > kMaxLoopStepsPerRepetition) {
    // Without [run] a tiny timing.sample_period_ms can pass the limit with the default 30 s.
    const auto error = [&](const std::string& problem) {
      return run ? run->error("duration_s", problem) : top.error("run.duration_s", problem);
    };
    throw error(fmt::format(
        "{:g} s is {} steps of {:g} ms for {} loops, {} loop-steps per repetition; at most {} "
        "(a repetition runs on one core and a stopped one is lost whole: at 40..200 ns per "
        "loop-step {} take 1..6 hours)",
        duration_s, work_text(steps), static_cast<double>(sim.sample_period) / 1e6, loops,
        work_text(loop_steps(loops, steps)), work_text(kMaxLoopStepsPerRepetition),
        work_text(kMaxLoopStepsPerRepetition)));
  }
  sim.step_count = static_cast<Step>(steps);
  scenario.trace_steps.last = sim.step_count - 1;
  if (!run) return;
  if (sim.step_count < 1) throw run->error("duration_s", "must cover at least one sampling period");
  sim.window.first = run->integer("evaluation_first_step").value_or(sim.window.first);
  sim.window.last = run->integer("evaluation_last_step").value_or(sim.window.last);
  if (sim.window.first < 0 || sim.window.last < sim.window.first || sim.window.last >= sim.step_count) {
    throw run->error("evaluation_last_step",
                     fmt::format("the evaluation window must satisfy 0 <= first <= last < {} (the "
                                 "steps of duration_s)", sim.step_count));
  }
  const auto repetitions = run->integer("repetitions").value_or(20);
  if (repetitions < 1 || repetitions > 100000) throw run->error("repetitions", "must be 1..100000");
  scenario.repetitions = static_cast<std::size_t>(repetitions);
  const auto seed = run->integer("seed").value_or(1);
  if (seed < 0) throw run->error("seed", "must be a whole number >= 0");
  sim.seed = static_cast<std::uint64_t>(seed);
  const auto threads = run->integer("threads").value_or(0);
  if (threads < 0 || threads > 1024) throw run->error("threads", "must be 0 (all cores) .. 1024");
  scenario.threads = static_cast<std::size_t>(threads);
  for (const std::int64_t loop : run->integers("trace_loops").value_or(std::vector<std::int64_t>{})) {
    if (loop < 1 || loop > static_cast<std::int64_t>(scenario.loop_classes.size())) {
      throw run->error("trace_loops", fmt::format("loop {} does not exist; loops are 1..{}", loop,
                                                  scenario.loop_classes.size()));
    }
    sim.traced_loops.push_back(static_cast<mac::LoopId>(loop));
  }
  const double trace_rows = loop_steps(sim.traced_loops.size(), static_cast<double>(sim.step_count));
  if (trace_rows > kMaxTraceRowsInMemory) {
    throw run->error("trace_loops", fmt::format(
        "{} traced loops × {} steps are {} trace rows per repetition; at most {} (a repetition "
        "holds its trace in memory, about 200 bytes a row: {} rows are about 1 GB); trace fewer "
        "loops or a shorter run",
        sim.traced_loops.size(), sim.step_count, work_text(trace_rows),
        work_text(kMaxTraceRowsInMemory), work_text(kMaxTraceRowsInMemory)));
  }
  scenario.trace_steps.first = run->integer("trace_first_step").value_or(0);
  scenario.trace_steps.last = run->integer("trace_last_step").value_or(sim.step_count - 1);
  if (scenario.trace_steps.first < 0 || scenario.trace_steps.last < scenario.trace_steps.first) {
    throw run->error("trace_last_step", "the traced steps must satisfy 0 <= trace_first_step <= trace_last_step");
  }
  if (run->has("divergence_threshold")) {
    const double threshold = *run->number("divergence_threshold");
    if (!(threshold > 0.0)) {
      throw run->error("divergence_threshold",
                       "must be a number > 0: the squared state norm |x|^2 above which a run "
                       "counts as diverged (docs/divergence.md; default 1e10, inf: only a "
                       "non-finite state)");
    }
    sim.divergence_threshold = threshold;
  }
  run->finish(kRunKeys);
}

// Each loop's period in ns (index loop − 1): its own, checked, or the network's T_s. A loop's
// own period is at least T_s (the shortest: the evaluation window, the beacon schedule's one
// slot per period and the bound count in it), holds a sampling instant in the evaluation window,
// and needs a class it can be discretised for (continuous_form) unless it equals T_s.
std::vector<DurationNs> checked_periods(const std::string& file,
                                        const std::vector<std::optional<PeriodSetting>>& periods,
                                        const RunScenario& scenario) {
  const sim::SimulationConfig& sim = scenario.simulation;
  const double network_ms = static_cast<double>(sim.sample_period) / 1e6;
  std::vector<DurationNs> result;
  for (std::size_t i = 0; i < periods.size(); ++i) {
    if (!periods[i]) {
      result.push_back(sim.sample_period);
      continue;
    }
    const PeriodSetting& setting = *periods[i];
    const DurationNs period = from_ms(setting.ms);
    const auto fail = [&](const std::string& problem) {
      return ConfigError(file, setting.key, fmt::format("loop {}: {}", i + 1, problem));
    };
    if (period < sim.sample_period) {
      throw fail(fmt::format("{:g} ms is shorter than timing.sample_period_ms ({:g} ms); the "
                             "network's period must be the shortest (the evaluation window, the "
                             "beacon schedule's one slot per period and the bound count in it): "
                             "allowed {:g} ms and up",
                             setting.ms, network_ms, network_ms));
    }
    if (period != sim.sample_period) {
      if (scenario.file.continuous_form(scenario.loop_classes[i]) == nullptr) {
        throw fail(fmt::format(
            "class \"{}\" is a discrete model, defined at one period (the network's, {:g} ms), "
            "so it cannot be sampled every {:g} ms; give the class in continuous time "
            "(continuous = {{A, B}}, pendulum = {{...}} or builtin = \"pendulum_physical\") to "
            "have it held at each loop's period",
            scenario.loop_classes[i], network_ms, setting.ms));
      }
      if (sim::window_at(sim.window, sim.sample_period, period).length() == 0) {
        throw fail(fmt::format("at {:g} ms it has no sampling instant in the evaluation window "
                               "(steps {}..{} of {:g} ms, run.evaluation_first_step and "
                               "run.evaluation_last_step); choose a shorter period or a longer "
                               "window",
                               setting.ms, sim.window.first, sim.window.last, network_ms));
      }
    }
    result.push_back(period);
  }
  return result;
}

// Class c's model at `period`: its own, or the zero-order hold of its continuous form there.
LtiSystem system_at(const ScenarioFile& file, const LoopClass& c, DurationNs period) {
  const ScenarioFile::ContinuousForm* form = file.continuous_form(c.name);
  if (form == nullptr || from_ms(form->sample_period_s * 1e3) == period) return c.system;
  const DiscreteModel discrete =
      zero_order_hold(form->A, form->B, static_cast<double>(period) / 1e9);
  return LtiSystem(discrete.A, discrete.B, c.system.sigma(), c.system.Q(), c.system.R());
}

RunScenario run_scenario_of(toml::table root, const std::string& file,
                            const std::vector<std::string>& overrides) {
  for (const std::string& assignment : overrides) apply_override(root, assignment);
  TomlReader top(root, file, "");
  top.accept("sweep");  // scenario/sweep.hpp reads it
  RunScenario scenario;
  scenario.file = read_scenario_file(top, file);
  const std::vector<std::optional<PeriodSetting>> periods = read_network(top, scenario);
  read_protocol(top, scenario.protocol);
  scenario.medium_preset = read_timing_and_medium(top, scenario.protocol, scenario.simulation);
  read_run(top, scenario);
  top.finish(kTopLevelKeys);
  const std::vector<DurationNs> loop_periods = checked_periods(file, periods, scenario);
  // One LQR design per class and period, shared by its loops.
  std::vector<sim::LoopSetup> designs;
  for (std::size_t i = 0; i < scenario.loop_classes.size(); ++i) {
    const std::string& name = scenario.loop_classes[i];
    const DurationNs period = loop_periods[i];
    const auto design = std::find_if(designs.begin(), designs.end(), [&](const sim::LoopSetup& d) {
      return d.class_name == name && d.sample_period.value_or(0) == period;
    });
    if (design != designs.end()) {
      scenario.simulation.loops.push_back(*design);
      continue;
    }
    const LoopClass& c = *std::find_if(scenario.file.loop_classes.begin(),
                                       scenario.file.loop_classes.end(),
                                       [&](const LoopClass& one) { return one.name == name; });
    try {
      const LtiSystem system = system_at(scenario.file, c, period);
      designs.push_back(sim::LoopSetup{c.name, system, design_lqr(system), std::nullopt, period});
    } catch (const ModelError& e) {
      throw ConfigError(file, "loop_class." + c.name, e.what());
    }
    scenario.simulation.loops.push_back(designs.back());
  }
  // A loop at the network's period has none of its own (the simulator's rounds).
  for (sim::LoopSetup& loop : scenario.simulation.loops) {
    if (loop.sample_period == scenario.simulation.sample_period) loop.sample_period.reset();
  }
  for (const RunScenario::LoopOverride& o : scenario.link_overrides) {
    medium::LinkModel link = scenario.simulation.medium.default_link;
    if (o.rx_power_dbm) link.rx_power_dbm = *o.rx_power_dbm;
    if (o.loss_probability) link.loss_probability = *o.loss_probability;
    if (o.gilbert_elliott) link.gilbert_elliott = *o.gilbert_elliott;
    scenario.simulation.loops[o.loop - 1].uplink = link;
  }
  // The protocol's values as its factory checks them (an unknown policy, p outside [0, 1], ...),
  // reported on their key in this file.
  try {
    mac::ProtocolFactory(scenario.protocol,
                         mac::MacNetwork{scenario.simulation.loops.size(),
                                         scenario.simulation.sample_period,
                                         sim::loop_sample_periods(scenario.simulation)});
  } catch (const ModelError& e) {
    throw ConfigError(file, e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return scenario;
}

}  // namespace

RunScenario load_run_scenario(const std::string& file, const std::vector<std::string>& overrides) {
  return run_scenario_of(parse_toml_file(file), file, overrides);
}

RunScenario load_run_scenario_text(const std::string& text, const std::string& file,
                                   const std::vector<std::string>& overrides) {
  return run_scenario_of(parse_toml_text(text, file), file, overrides);
}

}  // namespace ncsmac
