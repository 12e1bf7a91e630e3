// The controller's remote state estimator (paper eq. estimator):
//   x̂[t] = A^Δ x[ν] + Σ_{q=1..Δ} A^{q−1} B u[t−q],   Δ[t] = t − ν(t),
// where (ν, x[ν]) is the freshest update received with ν < t and u the inputs applied since.
//
// Use per sampling instant t: x̂ = estimate(t); u = −L x̂; apply_input(t, u). Updates may be
// offered at any time between instants. Cost: O(n²) per step while no update arrives; an
// update generated d steps before the next estimate costs d matrix-vector products once
// (the inputs since ν are replayed), d being the delivery delay, usually 1 or 2.
#pragma once

#include <vector>

#include "ncsmac/core/linalg.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

class RemoteEstimator {
 public:
  // Before any update arrives the controller knows x[initial_step] = initial_state (the
  // paper's runs start with Δ[1] = 1, i.e. ν(1) = 0 and a known initial state).
  RemoteEstimator(const Matrix& A, const Matrix& B, Step initial_step, const Vector& initial_state);

  // Offers the update (ν, x[ν]). Returns true and keeps it when it is fresher than the one
  // held; an older or equally old update is ignored (false). x[ν] must have n entries.
  bool offer(Step generated_step, const Vector& state);

  // x̂[t]. Requires t ≥ the previous estimate's step and t > ν of the held update
  // (an update generated at t cannot inform u[t]); std::logic_error otherwise.
  const Vector& estimate(Step t);

  // Records u[t] for the step of the last estimate. Steps without a recorded input count as
  // u = 0. Requires t to be the last estimate's step.
  void apply_input(Step t, const Vector& input);

  // n = m = 1 only (scalar()): estimate(t)(0) and apply_input(t, [u]), inline on plain doubles
  // for the common case (no error, the ring buffer not full), bit for bit the same.
  bool scalar() const { return scalar_; }
  double estimate_scalar(Step t) {
    if (t == estimate_step_ + 1 && t > freshest_step_ && !needs_replay_) {
      // The usual step: one on from the last estimate with the input recorded at it (0 if
      // none), the general replay's only iteration.
      const double x = (0.0 + a_ * estimate_(0)) + b_ * scalar_input_at(estimate_step_);
      estimate_(0) = x;
      estimate_step_ = t;
      return x;
    }
    return estimate_scalar_replay(t);
  }
  void apply_input_scalar(Step t, double u) {
    if (t == estimate_step_ && t >= first_input_step_ &&
        first_input_step_ + static_cast<Step>(inputs_count_) == t && inputs_count_ < input_slots_) {
      // The next slot of the ring buffer: what the general path's loop appends, then fills.
      inputs_[(inputs_head_ + inputs_count_) & (input_slots_ - 1)] = u;
      ++inputs_count_;
      return;
    }
    record_input(t, &u, 1);
  }

  // x̂ of the last estimate (the initial state before the first).
  const Vector& last_estimate() const { return estimate_; }
  Step freshest_step() const { return freshest_step_; }  // ν
  Step estimate_step() const { return estimate_step_; }
  // Δ at the last estimate: estimate_step() − ν used by it.
  Step age() const { return estimate_step_ - used_step_; }

 private:
  // estimate_scalar after an update arrived, a skipped step, or for a wrong t (out of line:
  // once per delivery, not per step).
  double estimate_scalar_replay(Step t);
  Eigen::Map<const Vector> input_at(Step t) const;  // u[t] or zero, for freshest_step_ ≤ t
  double scalar_input_at(Step t) const {  // input_at(t)(0) for m = 1
    const Step offset = t - first_input_step_;
    if (offset < 0 || offset >= static_cast<Step>(inputs_count_)) return 0.0;
    return inputs_[(inputs_head_ + static_cast<std::size_t>(offset)) & (input_slots_ - 1)];
  }
  // apply_input for `size` entries at `input`.
  void record_input(Step t, const double* input, Eigen::Index size);

  // What every step reads or writes first, together (a simulator of many loops misses the
  // cache on every line a step touches), then what only replays and the general path need.
  // n = m = 1: the replay on plain doubles, bit for bit as Eigen ((0 + A x̂) + B u).
  bool scalar_ = false;
  bool needs_replay_ = false;
  double a_ = 0, b_ = 0;
  Step freshest_step_;   // ν of the held update
  Step used_step_;       // ν behind the current estimate
  Step estimate_step_;
  Step first_input_step_;
  // Ring buffer of u[first_input_step_ ..]: inputs since ν, kept for the replay; slot k holds
  // m = B.cols() doubles at inputs_[k·m ..] (one flat array: no allocation per slot).
  std::size_t input_slots_ = 8;  // a power of two (doubled when full): slot k is k & (slots − 1)
  std::size_t inputs_head_ = 0;
  std::size_t inputs_count_ = 0;
  std::vector<double> inputs_;
  Vector estimate_;
  Matrix A_, B_;
  Vector freshest_state_;  // x[ν]
  Vector scratch_, zero_input_;
};

}  // namespace ncsmac
