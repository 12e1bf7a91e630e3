#include "ncsmac/control/scalar_loop_batch.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>
#include <utility>

#include "ncsmac/control/plant.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

std::size_t ScalarLoopBatch::add(const LtiSystem& system, const LqrDesign& design,
                                 NoiseStream noise, double initial_state,
                                 EvaluationWindow window,
                                 std::shared_ptr<const ErrorModel> error_model) {
  if (system.state_dim() != 1 || system.input_dim() != 1) {
    throw ModelError("system", fmt::format("a scalar loop batch takes n = m = 1, got n = {}, m = {}",
                                           system.state_dim(), system.input_dim()));
  }
  if (!error_model) throw std::invalid_argument("ScalarLoopBatch: the error model must not be null");
  Loop loop(std::move(noise), window);
  loop.x = initial_state;
  loop.estimate = initial_state;
  loop.freshest_state = initial_state;
  loop.a = system.A()(0, 0);
  loop.b = system.B()(0, 0);
  loop.f = noise_factor(system.sigma())(0, 0);  // as Plant's F
  loop.l = design.L(0, 0);
  loop.q = system.Q()(0, 0);
  loop.r = system.R()(0, 0);
  loop.error_model = error_model.get();
  loops_.push_back(std::move(loop));
  owners_.push_back(std::move(error_model));
  return loops_.size() - 1;
}

bool ScalarLoopBatch::offer_update(std::size_t k, Step generated_step, double state) {
  Loop& loop = loops_[k];
  if (generated_step <= loop.freshest_step) return false;
  // Inputs before the new ν are no longer needed for any replay.
  InputRing& ring = loop.ring;
  const auto drop = static_cast<std::size_t>(
      std::min<Step>(generated_step - ring.first, static_cast<Step>(ring.count)));
  ring.head = (ring.head + drop) & (ring.values.size() - 1);
  ring.count -= drop;
  ring.first = generated_step;
  loop.freshest_step = generated_step;
  loop.freshest_state = state;
  loop.needs_replay = true;
  return true;
}

// RemoteEstimator::estimate for n = m = 1, with its checks: x̂[t] from x[ν] and the inputs
// since ν after an update, else from the last estimate.
double ScalarLoopBatch::replay(Loop& loop, Step t) {
  if (t < loop.estimate_step) {
    throw std::logic_error(fmt::format("ScalarLoopBatch: estimate at step {} after step {}", t,
                                       loop.estimate_step));
  }
  if (t <= loop.freshest_step && !(t == loop.estimate_step && !loop.needs_replay)) {
    throw std::logic_error(fmt::format(
        "ScalarLoopBatch: the held update was generated at step {} and cannot inform the "
        "estimate at step {} (paper: nu(t) < t)", loop.freshest_step, t));
  }
  Step from = loop.estimate_step;
  if (loop.needs_replay) {
    loop.estimate = loop.freshest_state;
    from = loop.freshest_step;
    loop.used_step = loop.freshest_step;
    loop.needs_replay = false;
  }
  double x = loop.estimate;
  for (Step s = from; s < t; ++s) x = (0.0 + loop.a * x) + loop.b * input_at(loop.ring, s);
  loop.estimate = x;
  loop.estimate_step = t;
  return x;
}

void ScalarLoopBatch::record_input_slow(InputRing& ring, Step t, double u) {
  if (t < ring.first) return;  // before the held update: never replayed
  // Steps skipped since the last recorded input hold u = 0.
  while (ring.first + static_cast<Step>(ring.count) <= t) {
    const std::size_t slots = ring.values.size();
    if (ring.count == slots) {
      // The full ring is [head, slots) followed by [0, head): two block copies.
      std::vector<double> grown(2 * slots, 0.0);
      const auto head = static_cast<std::ptrdiff_t>(ring.head);
      std::copy(ring.values.begin() + head, ring.values.end(), grown.begin());
      std::copy(ring.values.begin(), ring.values.begin() + head,
                grown.begin() + (static_cast<std::ptrdiff_t>(slots) - head));
      ring.values = std::move(grown);
      ring.head = 0;
    }
    ring.values[(ring.head + ring.count) & (ring.values.size() - 1)] = 0.0;
    ++ring.count;
  }
  ring.values[(ring.head + static_cast<std::size_t>(t - ring.first)) & (ring.values.size() - 1)] = u;
}

}  // namespace ncsmac
