// The parts of the Python module `ncsmac._ncsmac` (python/src/module.cpp defines it), one
// function per concept, each adding its functions to the module.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace ncsmac::python {

void bind_inspect(pybind11::module_& module);
void bind_run(pybind11::module_& module);
void bind_bound(pybind11::module_& module);

// Scenario overrides from Python: None, a dict {key: value} (values rendered as TOML: str
// quoted, bool lowercase, numbers as they print, lists recursively) or a list of "key=value"
// strings as `ncsmac run --set` takes them.
std::vector<std::string> overrides_of(const pybind11::handle& overrides);

}  // namespace ncsmac::python
