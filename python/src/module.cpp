// `import ncsmac`: the simulator, the scenario files and the bound from Python
// (docs/python.md). Errors in scenarios raise ValueError with the file and key
// (ncsmac::ConfigError), as the command line prints them.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_ncsmac, module) {
  module.doc() = "ncsmac: task-oriented MAC scheduling for networked control systems";
  module.attr("__version__") = std::string(ncsmac::kVersionAndRevision);
  py::register_exception<ncsmac::ConfigError>(module, "ConfigError", PyExc_ValueError);
  ncsmac::python::bind_inspect(module);
  ncsmac::python::bind_run(module);
  ncsmac::python::bind_bound(module);
}
