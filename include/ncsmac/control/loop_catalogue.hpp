// The paper's loop classes, by name (section "Experimental Results and Evaluation" and the
// case study):
//   easy  A = 1.0 │ mid  A = 1.1 │ hard  A = 1.2     with B = 1, Σ = 1, Q = 100, R = 1
//   pendulum           the printed 100 Hz Ã, B̃, Σ̃, Q = diag(5000, 0, 100, 0), R = 1
//   pendulum_physical  the exact zero-order hold (T_s = 10 ms) of the physical parameters,
//                      with the printed Σ̃, Q and R
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "ncsmac/control/lti_system.hpp"

namespace ncsmac {

struct LoopClass {
  std::string name;
  std::string description;
  LtiSystem system;
};

std::span<const std::string_view> builtin_loop_class_names();

// std::out_of_range naming the allowed names when `name` is not one of them.
LoopClass builtin_loop_class(std::string_view name);

// The paper's sampling period, T_s = 10 ms.
inline constexpr double kPaperSamplePeriodS = 0.01;

}  // namespace ncsmac
