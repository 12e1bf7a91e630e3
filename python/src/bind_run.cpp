// ncsmac.run(file, overrides=None, repetitions=None, threads=None, seed=None, trace=(),
// policy=None): simulate a scenario's repetitions and return the KPIs as numpy arrays, named as
// the result store's columns (sim/run_kpis.hpp, the one list of KPIs), plus the traces of the
// loops asked for; `policy`, a Python function, schedules in place of the protocol's own
// (python_policy.hpp). The sweep of the file is not applied: a point is the file plus `overrides`
// (ncsmac.sweep(file) lists the points' overrides).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "python_policy.hpp"
#include "ncsmac/experiment/repetitions.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/scenario/sweep.hpp"
#include "ncsmac/sim/attach_protocol.hpp"
#include "ncsmac/sim/run_kpis.hpp"
#include "ncsmac/sim/simulator.hpp"

namespace py = pybind11;

namespace ncsmac::python {
namespace {

std::string toml_value(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) {
    std::string text = value.cast<std::string>();
    std::string quoted = "\"";
    for (const char c : text) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += c;
    }
    return quoted + "\"";
  }
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) {
    return py::str(value).cast<std::string>();
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string text = "[";
    bool first = true;
    for (const py::handle item : value) {
      text += (first ? "" : ", ") + toml_value(item);
      first = false;
    }
    return text + "]";
  }
  throw py::type_error("ncsmac: an override value must be bool, int, float, str or a list of them, got " +
                       py::str(value.get_type()).cast<std::string>());
}

// KPI values of `records` as one numpy array: int64 for counts, float64 otherwise.
template <typename Record, typename Kpi>
py::array column(const Kpi& kpi, const std::vector<const Record*>& records,
                 std::vector<py::ssize_t> shape) {
  if (kpi.is_count()) {
    py::array_t<std::int64_t> values(shape);
    auto* out = values.mutable_data();
    for (std::size_t i = 0; i < records.size(); ++i) {
      out[i] = std::get<CountKpiReader<Record>>(kpi.read)(*records[i]);
    }
    return values;
  }
  py::array_t<double> values(shape);
  auto* out = values.mutable_data();
  for (std::size_t i = 0; i < records.size(); ++i) out[i] = kpi.number(*records[i]);
  return values;
}

py::array_t<double> rows_matrix(const std::vector<const sim::TraceRow*>& rows,
                                std::vector<double> sim::TraceRow::*field) {
  const std::size_t width = rows.empty() ? 0 : (rows.front()->*field).size();
  py::array_t<double> values({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(width)});
  auto* out = values.mutable_data();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < width; ++c) out[r * width + c] = (rows[r]->*field)[c];
  }
  return values;
}

py::dict trace_of(const std::vector<sim::RunResult>& runs, mac::LoopId loop) {
  std::vector<const sim::TraceRow*> rows;
  std::vector<std::int64_t> repetition;
  for (const sim::RunResult& run : runs) {
    for (const sim::TraceRow& row : run.trace) {
      if (row.loop != loop) continue;
      rows.push_back(&row);
      repetition.push_back(static_cast<std::int64_t>(run.repetition));
    }
  }
  std::vector<std::int64_t> steps;
  std::vector<std::int64_t> ages;
  for (const sim::TraceRow* row : rows) {
    steps.push_back(row->step);
    ages.push_back(row->age);
  }
  py::dict trace;
  trace["repetition"] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(repetition.size()), repetition.data());
  trace["step"] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(steps.size()), steps.data());
  trace["age"] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(ages.size()), ages.data());
  trace["state"] = rows_matrix(rows, &sim::TraceRow::state);
  trace["estimate"] = rows_matrix(rows, &sim::TraceRow::estimate);
  trace["input"] = rows_matrix(rows, &sim::TraceRow::input);
  return trace;
}

py::dict run(const std::string& file, const py::object& overrides,
             std::optional<std::size_t> repetitions, std::optional<std::size_t> threads,
             std::optional<std::uint64_t> seed, const std::vector<mac::LoopId>& trace,
             const py::object& policy) {
  RunScenario scenario = load_run_scenario(file, overrides_of(overrides));
  sim::SimulationConfig config = scenario.simulation;
  if (seed) config.seed = *seed;
  for (const mac::LoopId loop : trace) {
    if (loop < 1 || loop > config.loops.size()) {
      throw py::value_error("ncsmac.run: trace names loop " + std::to_string(loop) +
                            "; the scenario has loops 1.." + std::to_string(config.loops.size()));
    }
  }
  if (!trace.empty()) config.traced_loops = trace;
  if (policy.is_none()) {
    sim::attach_protocol(scenario.protocol, config);
  } else {
    if (!PyCallable_Check(policy.ptr())) {
      throw py::type_error("ncsmac.run: policy must be a function of the views, got " +
                           py::str(policy.get_type()).cast<std::string>());
    }
    const std::string name =
        py::hasattr(policy, "__name__") ? policy.attr("__name__").cast<std::string>() : "python";
    try {
      sim::attach_protocol(scenario.protocol, config, python_policy_maker(policy, name));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("ncsmac.run: ") + e.what());
    }
  }
  const std::size_t count = repetitions.value_or(scenario.repetitions);
  std::vector<sim::RunResult> runs;
  if (policy.is_none()) {
    py::gil_scoped_release unlocked;
    runs = experiment::run_repetitions(config, count, threads.value_or(scenario.threads));
  } else {
    // A Python policy runs the repetitions in order on this thread: its calls hold the GIL
    // anyway, a function with state sees them in order, and taking the GIL back on the thread
    // that released it is cheap (a worker thread would need a new Python thread state each call).
    py::gil_scoped_release unlocked;
    for (std::size_t r = 0; r < count; ++r) {
      try {
        runs.push_back(sim::simulate(config, r));
      } catch (const std::exception& e) {
        throw std::runtime_error("repetition " + std::to_string(r) + ": " + e.what());
      }
    }
  }
  std::vector<const sim::RunResult*> by_repetition;
  std::vector<const sim::LoopResult*> by_loop;  // repetition-major
  for (const sim::RunResult& r : runs) {
    by_repetition.push_back(&r);
    for (const sim::LoopResult& l : r.loops) by_loop.push_back(&l);
  }
  const auto reps = static_cast<py::ssize_t>(runs.size());
  const auto loops = static_cast<py::ssize_t>(config.loops.size());
  py::dict network;
  for (const auto& kpi : sim::kRepetitionKpis) {
    network[py::str(std::string(kpi.name))] = column<sim::RunResult>(kpi, by_repetition, {reps});
  }
  py::dict per_loop;
  for (const auto& kpi : sim::kLoopKpis) {
    per_loop[py::str(std::string(kpi.name))] = column<sim::LoopResult>(kpi, by_loop, {reps, loops});
  }
  py::dict traces;
  for (const mac::LoopId loop : trace) traces[py::int_(loop)] = trace_of(runs, loop);
  py::dict result;
  result["file"] = file;
  result["protocol"] = scenario.protocol.name;
  result["classes"] = scenario.loop_classes;
  result["repetitions"] = runs.size();
  result["network"] = network;
  result["loops"] = per_loop;
  result["trace"] = traces;
  return result;
}

py::list sweep(const std::string& file, const py::object& overrides) {
  const Sweep points = load_sweep(file, overrides_of(overrides));
  py::list list;
  for (const SweepPoint& point : points.points) {
    py::dict entry;
    entry["label"] = point.label;
    entry["overrides"] = point.assignments();
    list.append(entry);
  }
  return list;
}

}  // namespace

std::vector<std::string> overrides_of(const py::handle& overrides) {
  std::vector<std::string> assignments;
  if (overrides.is_none()) return assignments;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>()) {
      assignments.push_back(py::str(key).cast<std::string>() + "=" + toml_value(value));
    }
    return assignments;
  }
  for (const py::handle item : overrides) assignments.push_back(py::str(item).cast<std::string>());
  return assignments;
}

void bind_run(py::module_& module) {
  module.def("run", &run, py::arg("file"), py::arg("overrides") = py::none(),
             py::arg("repetitions") = py::none(), py::arg("threads") = py::none(),
             py::arg("seed") = py::none(), py::arg("trace") = std::vector<mac::LoopId>{},
             py::arg("policy") = py::none(),
             "Simulate a scenario file's repetitions (with overrides: a dict {key: value} or a "
             "list of 'key=value'); returns a dict: 'network' {kpi: array[repetitions]}, 'loops' "
             "{kpi: array[repetitions, loops]}, 'trace' {loop: {'step', 'age', 'state', ...}}. "
             "policy: a function of the views {'loop', 'age', 'reliability', 'mse', 'nmse', "
             "'control_cost', 'time_s', 'grant'} returning the loop to grant, in place of the "
             "scheduled protocol's own policy (repetitions then run in order on this thread).");
  module.def("sweep", &sweep, py::arg("file"), py::arg("overrides") = py::none(),
             "The sweep points of a scenario file: [{'label', 'overrides'}], each point's "
             "overrides ready for run().");
}

}  // namespace ncsmac::python
