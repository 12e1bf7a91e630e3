// A scenario file (TOML). This is the start of the format the simulator extends; so far:
//
//   [scenario]                    optional: name, description
//   [loop_class.NAME]             one table per loop class, exactly one of
//     builtin = "easy"            a catalogue class (easy, mid, hard, pendulum,
//                                 pendulum_physical); sigma, Q, R may override its own
//     A, B, sigma, Q, R           a discrete model given by its matrices
//     continuous = {A, B}         a continuous model, zero-order hold with sample_period_s
//     pendulum = {M, m, b, l, I, g}  the cart-pole from physical parameters (paper's table
//                                 for the ones not given), zero-order hold with
//                                 sample_period_s (default 0.01); sigma, Q, R default to
//                                 the paper's Σ̃, diag(5000, 0, 100, 0), 1
//     description = "..."         optional
//
// Unknown keys are errors; every error names the file, the key and what is allowed.
#pragma once

#include <string>
#include <vector>

#include "ncsmac/control/loop_catalogue.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

struct ScenarioFile {
  std::string file;
  std::string name;
  std::string description;
  std::vector<LoopClass> loop_classes;  // in file order
  // The continuous-time model of each class given as one (continuous = {A, B}, pendulum = {...},
  // builtin = "pendulum_physical"), in file order: its loop_classes entry is the zero-order hold
  // at sample_period_s, and a loop at another period is held at its own (run_scenario.hpp).
  struct ContinuousForm {
    std::string class_name;
    Matrix A, B;
    double sample_period_s = 0;
  };
  std::vector<ContinuousForm> continuous_forms;
  // The form of class `name`, nullptr for a class given in discrete time.
  const ContinuousForm* continuous_form(const std::string& class_name) const;
};

// Throws ConfigError. The sections of a run scenario (network, protocol, timing, medium, run;
// see run_scenario.hpp) are allowed and left unread.
ScenarioFile load_scenario_file(const std::string& file);

class TomlReader;
// The same from an already parsed top-level table (the run loader reads the rest).
ScenarioFile read_scenario_file(TomlReader& top, const std::string& file);

}  // namespace ncsmac
