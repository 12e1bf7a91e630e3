#include "ncsmac/scenario/scenario_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ncsmac/control/inverted_pendulum.hpp"
#include "ncsmac/control/zero_order_hold.hpp"
#include "ncsmac/scenario/toml_reader.hpp"

namespace ncsmac {
namespace {

const std::vector<std::string> kTopLevelKeys = {"scenario", "loop_class", "network", "protocol",
                                                "timing",   "medium",     "run",     "sweep"};
const std::vector<std::string> kScenarioKeys = {"name", "description"};
const std::vector<std::string> kLoopClassKeys = {"builtin",    "A",         "B",
                                                 "sigma",      "Q",         "R",
                                                 "continuous", "pendulum",  "sample_period_s",
                                                 "description"};
const std::vector<std::string> kContinuousKeys = {"A", "B"};
const std::vector<std::string> kPendulumKeys = {"M", "m", "b", "l", "I", "g"};

Matrix required_matrix(TomlReader& reader, const std::string& key, const std::string& why) {
  auto value = reader.matrix(key);
  if (!value) throw reader.error(key, fmt::format("is required {}", why));
  return *value;
}

double sample_period(TomlReader& reader, double fallback) {
  const double period = reader.number("sample_period_s").value_or(fallback);
  if (!(std::isfinite(period) && period > 0.0)) {
    throw reader.error("sample_period_s", "must be a number of seconds > 0, e.g. 0.01");
  }
  return period;
}

// The model of one [loop_class.NAME] table, and its continuous form when it has one.
// ModelErrors become ConfigErrors on the field.
LoopClass read_loop_class(TomlReader& reader, const std::string& name,
                          std::vector<ScenarioFile::ContinuousForm>& forms_out) {
  const int forms = int(reader.has("builtin")) + int(reader.has("A")) +
                    int(reader.has("continuous")) + int(reader.has("pendulum"));
  if (forms != 1) {
    throw reader.error("", fmt::format("a loop class needs exactly one of builtin = \"{}\", "
                                       "A = <matrix>, continuous = {{A, B}} or pendulum = {{...}}; "
                                       "found {}",
                                       fmt::join(builtin_loop_class_names(), "\" | \""), forms));
  }
  const std::string description = reader.string("description").value_or("");
  // Field names in ModelError map to keys in this table, except where noted.
  std::string field_prefix;
  try {
    if (auto builtin = reader.string("builtin")) {
      LoopClass base = [&] {
        try {
          return builtin_loop_class(*builtin);
        } catch (const std::out_of_range& e) {
          throw reader.error("builtin", e.what());
        }
      }();
      if (reader.has("B") || reader.has("continuous") || reader.has("sample_period_s")) {
        throw reader.error("builtin", "a built-in class takes only sigma, Q and R as overrides");
      }
      if (*builtin == "pendulum_physical") {
        const ContinuousModel physical = inverted_pendulum_continuous(PendulumParameters{});
        forms_out.push_back({name, physical.A, physical.B, kPaperSamplePeriodS});
      }
      const LtiSystem& s = base.system;
      LtiSystem system(s.A(), s.B(), reader.matrix("sigma").value_or(s.sigma()),
                       reader.matrix("Q").value_or(s.Q()), reader.matrix("R").value_or(s.R()));
      return {name, description.empty() ? base.description : description, std::move(system)};
    }
    if (reader.has("A")) {
      const std::string why = "for a loop class given by its matrices";
      Matrix A = required_matrix(reader, "A", why);
      Matrix B = required_matrix(reader, "B", why);
      LtiSystem system(std::move(A), std::move(B), required_matrix(reader, "sigma", why),
                       required_matrix(reader, "Q", why), required_matrix(reader, "R", why));
      return {name, description, std::move(system)};
    }
    if (auto continuous = reader.table("continuous")) {
      const std::string why = "in continuous = {A = ..., B = ...}";
      Matrix Ac = required_matrix(*continuous, "A", why);
      Matrix Bc = required_matrix(*continuous, "B", why);
      continuous->finish(kContinuousKeys);
      if (!reader.has("sample_period_s")) {
        throw reader.error("sample_period_s", "is required with continuous (seconds, e.g. 0.01)");
      }
      field_prefix = "continuous.";
      const double period_s = sample_period(reader, 0.0);
      const DiscreteModel discrete = zero_order_hold(Ac, Bc, period_s);
      field_prefix.clear();
      forms_out.push_back({name, Ac, Bc, period_s});
      const std::string why_weights = "for a continuous loop class";
      LtiSystem system(discrete.A, discrete.B, required_matrix(reader, "sigma", why_weights),
                       required_matrix(reader, "Q", why_weights),
                       required_matrix(reader, "R", why_weights));
      return {name, description, std::move(system)};
    }
    auto pendulum = reader.table("pendulum");
    PendulumParameters p;
    p.cart_mass_kg = pendulum->number("M").value_or(p.cart_mass_kg);
    p.pendulum_mass_kg = pendulum->number("m").value_or(p.pendulum_mass_kg);
    p.cart_friction_n_s_per_m = pendulum->number("b").value_or(p.cart_friction_n_s_per_m);
    p.length_to_com_m = pendulum->number("l").value_or(p.length_to_com_m);
    p.inertia_kg_m2 = pendulum->number("I").value_or(p.inertia_kg_m2);
    p.gravity_m_per_s2 = pendulum->number("g").value_or(p.gravity_m_per_s2);
    pendulum->finish(kPendulumKeys);
    field_prefix = "pendulum.";
    const ContinuousModel continuous = inverted_pendulum_continuous(p);
    field_prefix.clear();
    const double period_s = sample_period(reader, kPaperSamplePeriodS);
    const DiscreteModel discrete = zero_order_hold(continuous.A, continuous.B, period_s);
    forms_out.push_back({name, continuous.A, continuous.B, period_s});
    LtiSystem system(discrete.A, discrete.B,
                     reader.matrix("sigma").value_or(paper_pendulum_sigma()),
                     reader.matrix("Q").value_or(paper_pendulum_Q()),
                     reader.matrix("R").value_or(paper_pendulum_R()));
    return {name, description, std::move(system)};
  } catch (const ModelError& e) {
    std::string problem = e.what();
    const std::string prefix = e.field() + ": ";
    if (problem.rfind(prefix, 0) == 0) problem.erase(0, prefix.size());
    throw reader.error(field_prefix + e.field(), problem);
  }
}

}  // namespace

ScenarioFile load_scenario_file(const std::string& file) {
  const toml::table root = parse_toml_file(file);
  TomlReader top(root, file, "");
  for (const char* section : {"network", "protocol", "timing", "medium", "run", "sweep"}) {
    top.accept(section);
  }
  ScenarioFile scenario = read_scenario_file(top, file);
  top.finish(kTopLevelKeys);
  return scenario;
}

ScenarioFile read_scenario_file(TomlReader& top, const std::string& file) {
  ScenarioFile scenario;
  scenario.file = file;
  if (auto header = top.table("scenario")) {
    scenario.name = header->string("name").value_or("");
    scenario.description = header->string("description").value_or("");
    header->finish(kScenarioKeys);
  }
  if (auto classes = top.table("loop_class")) {
    for (const std::string& name : classes->keys_in_file_order()) {
      auto table = classes->table(name);
      scenario.loop_classes.push_back(read_loop_class(*table, name, scenario.continuous_forms));
      table->finish(kLoopClassKeys);
    }
  }
  if (scenario.loop_classes.empty()) {
    throw ConfigError(file, "loop_class", "no loop class defined; add e.g. [loop_class.easy] "
                                          "with builtin = \"easy\"");
  }
  return scenario;
}

const ScenarioFile::ContinuousForm* ScenarioFile::continuous_form(
    const std::string& class_name) const {
  for (const ContinuousForm& form : continuous_forms) {
    if (form.class_name == class_name) return &form;
  }
  return nullptr;
}

}  // namespace ncsmac
