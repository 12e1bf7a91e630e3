#include "ncsmac/control/loop_catalogue.hpp"

#include <array>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>

#include "ncsmac/control/inverted_pendulum.hpp"
#include "ncsmac/control/zero_order_hold.hpp"

namespace ncsmac {
namespace {

constexpr std::array<std::string_view, 5> kNames = {"easy", "mid", "hard", "pendulum",
                                                    "pendulum_physical"};

LtiSystem scalar_loop(double a) {
  return LtiSystem(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0),
                   Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 100.0),
                   Matrix::Constant(1, 1, 1.0));
}

}  // namespace

std::span<const std::string_view> builtin_loop_class_names() { return kNames; }

LoopClass builtin_loop_class(std::string_view name) {
  if (name == "easy") return {"easy", "scalar loop, A = 1.0 (paper's I_easy)", scalar_loop(1.0)};
  if (name == "mid") return {"mid", "scalar loop, A = 1.1 (paper's I_mid)", scalar_loop(1.1)};
  if (name == "hard") return {"hard", "scalar loop, A = 1.2 (paper's I_hard)", scalar_loop(1.2)};
  if (name == "pendulum") {
    return {"pendulum", "inverted pendulum, the paper's printed 100 Hz matrices",
            LtiSystem(paper_pendulum_A(), paper_pendulum_B(), paper_pendulum_sigma(),
                      paper_pendulum_Q(), paper_pendulum_R())};
  }
  if (name == "pendulum_physical") {
    const ContinuousModel continuous = inverted_pendulum_continuous(PendulumParameters{});
    const DiscreteModel discrete =
        zero_order_hold(continuous.A, continuous.B, kPaperSamplePeriodS);
    return {"pendulum_physical",
            "inverted pendulum, exact zero-order hold of the paper's physical parameters",
            LtiSystem(discrete.A, discrete.B, paper_pendulum_sigma(), paper_pendulum_Q(),
                      paper_pendulum_R())};
  }
  throw std::out_of_range(fmt::format("unknown built-in loop class \"{}\"; allowed: {}", name,
                                      fmt::join(kNames, ", ")));
}

}  // namespace ncsmac
