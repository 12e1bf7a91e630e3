// ncsmac.bound(file, overrides=None, metric="mse" (or "nmse", "control_cost", "lqg_cost"), max_age=10000, attempts_per_slot=1.0): the
// lower bound on the network-mean metric that no scheduler can beat (docs/bound.md), for the
// scenario's network.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/run_scenario.hpp"
#include "ncsmac/sim/bound_inputs.hpp"
#include "ncsmac/theory/scheduling_bound.hpp"

namespace py = pybind11;

namespace ncsmac::python {
namespace {

py::dict bound(const std::string& file, const py::object& overrides, const std::string& metric,
               Step max_age, double attempts_per_slot) {
  const std::optional<sim::BoundMetric> which = sim::bound_metric_named(metric);
  if (!which) {
    throw py::value_error("ncsmac.bound: metric must be one of " + sim::bound_metric_names() +
                          ", got \"" + metric + "\"");
  }
  if (max_age < 1) throw py::value_error("ncsmac.bound: max_age must be >= 1");
  const RunScenario scenario = load_run_scenario(file, overrides_of(overrides));
  if (scenario.protocol.slot_duration != scenario.simulation.sample_period) {
    throw ConfigError(file, "protocol.slot_ms",
                      "the bound assumes one slot per sampling period (timing.sample_period_ms)");
  }
  const theory::SchedulingBound result = theory::scheduling_lower_bound(
      sim::bound_loops(scenario.simulation, *which, max_age), attempts_per_slot);
  py::dict out;
  out["value"] = result.value;
  out["price"] = result.price;
  out["attempts_per_slot"] = result.attempts_per_slot;
  out["delivery_rates"] = py::array_t<double>(static_cast<py::ssize_t>(result.delivery_rates.size()),
                                              result.delivery_rates.data());
  return out;
}

}  // namespace

void bind_bound(py::module_& module) {
  module.def("bound", &bound, py::arg("file"), py::arg("overrides") = py::none(),
             py::arg("metric") = "mse", py::arg("max_age") = 10'000,
             py::arg("attempts_per_slot") = 1.0,
             "Lower bound on the network-mean MSE, nMSE, control cost or LQG cost of the scenario's network under any "
             "scheduler (docs/bound.md): {'value', 'price', 'attempts_per_slot', "
             "'delivery_rates'}.");
}

}  // namespace ncsmac::python
