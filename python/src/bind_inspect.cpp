// ncsmac.inspect(file, max_age=20) and ncsmac.protocols(): what a scenario's loop classes are
// (matrices, LQR design, MSE and nMSE per age, as `ncsmac inspect` prints them) and which
// protocols a scenario can name.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "ncsmac/control/error_model.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/scenario/scenario_file.hpp"

namespace py = pybind11;

namespace ncsmac::python {
namespace {

py::list inspect(const std::string& file, int max_age) {
  if (max_age < 1) throw py::value_error("ncsmac.inspect: max_age must be >= 1");
  const ScenarioFile scenario = load_scenario_file(file);
  py::list classes;
  for (const LoopClass& loop : scenario.loop_classes) {
    const LtiSystem& s = loop.system;
    LqrDesign design;
    try {
      design = design_lqr(s);
    } catch (const ModelError& e) {
      throw ConfigError(scenario.file, "loop_class." + loop.name, e.what());
    }
    const ErrorModel errors(s.A(), s.sigma());
    py::array_t<double> mse(max_age);
    py::array_t<double> nmse(max_age);
    for (int age = 1; age <= max_age; ++age) {
      mse.mutable_at(age - 1) = errors.mse(age);
      nmse.mutable_at(age - 1) = errors.nmse(age);
    }
    py::dict entry;
    entry["name"] = loop.name;
    entry["description"] = loop.description;
    entry["A"] = s.A();
    entry["B"] = s.B();
    entry["sigma"] = s.sigma();
    entry["Q"] = s.Q();
    entry["R"] = s.R();
    entry["P"] = design.P;
    entry["L"] = design.L;
    entry["open_loop_spectral_radius"] = design.open_loop_spectral_radius;
    entry["closed_loop_spectral_radius"] = design.closed_loop_spectral_radius;
    entry["mse"] = mse;   // index Δ − 1
    entry["nmse"] = nmse;
    classes.append(entry);
  }
  return classes;
}

py::list protocols() {
  py::list list;
  for (const mac::ProtocolInfo& p : mac::registered_protocols()) {
    py::dict entry;
    entry["name"] = std::string(p.name);
    entry["label"] = std::string(p.label);
    entry["mechanism"] = std::string(mac::name(p.mechanism));
    entry["scheduled"] = mac::is_scheduled(p.mechanism);
    entry["policy"] = std::string(p.policy);
    entry["description"] = std::string(p.description);
    entry["defaults"] = std::string(p.defaults);
    list.append(entry);
  }
  return list;
}

}  // namespace

void bind_inspect(py::module_& module) {
  module.def("inspect", &inspect, py::arg("file"), py::arg("max_age") = 20,
             "Each loop class of a scenario file: its matrices and LQR design (numpy arrays) "
             "and MSE/nMSE for ages 1..max_age (index age - 1).");
  module.def("protocols", &protocols, "The protocols a scenario's protocol.name can name.");
}

}  // namespace ncsmac::python
