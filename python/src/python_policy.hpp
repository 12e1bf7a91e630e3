// A scheduling policy written in Python (mac/scheduling_policy.hpp): a callable that takes the
// per-loop views of one grant and returns the loop to grant. It runs on either scheduled
// mechanism (the beacon schedule asks once per slot of a frame, polling once per poll).
//
// The callable gets one dict: "loop", "age" (Δ̃, in sampling periods) and "reliability" (r^ch)
// as numpy arrays over loops 1..N in id order, "mse", "nmse" and "control_cost" of each loop at
// its age (paper eqs. MSEage, normalizedMSE; docs/control.md), and the scalars "time_s" (the
// gateway's clock) and "grant" (the slot index, or the number of polls sent before). It must
// return one of the ids in "loop"; anything else, or an exception, stops the run with a
// RuntimeError naming what it returned.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "ncsmac/mac/protocol_factory.hpp"

namespace ncsmac::python {

// A maker of policies that each call `function` (with the GIL held) and report as `name`.
mac::PolicyMaker python_policy_maker(pybind11::object function, std::string name);

}  // namespace ncsmac::python
