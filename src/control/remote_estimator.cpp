#include "ncsmac/control/remote_estimator.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

RemoteEstimator::RemoteEstimator(const Matrix& A, const Matrix& B, Step initial_step,
                                 const Vector& initial_state)
    : freshest_step_(initial_step),
      used_step_(initial_step),
      estimate_step_(initial_step),
      first_input_step_(initial_step),
      inputs_(8 * static_cast<std::size_t>(B.cols()), 0.0),
      estimate_(initial_state),
      A_(A),
      B_(B),
      freshest_state_(initial_state),
      scratch_(A.rows()),
      zero_input_(Vector::Zero(B.cols())) {
  if (initial_state.size() != A.rows()) {
    throw ModelError("initial_state",
                     fmt::format("must have {} entries, has {}", A.rows(), initial_state.size()));
  }
  if (A_.rows() == 1 && B_.cols() == 1) {
    scalar_ = true;
    a_ = A_(0, 0);
    b_ = B_(0, 0);
  }
}

bool RemoteEstimator::offer(Step generated_step, const Vector& state) {
  if (generated_step <= freshest_step_) return false;
  if (state.size() != A_.rows()) {
    throw ModelError("update state",
                     fmt::format("must have {} entries, has {}", A_.rows(), state.size()));
  }
  // Inputs before the new ν are no longer needed for any replay.
  const Step drop = std::min<Step>(generated_step - first_input_step_,
                                   static_cast<Step>(inputs_count_));
  inputs_head_ = (inputs_head_ + static_cast<std::size_t>(drop)) & (input_slots_ - 1);
  inputs_count_ -= static_cast<std::size_t>(drop);
  first_input_step_ = generated_step;
  freshest_step_ = generated_step;
  freshest_state_ = state;
  needs_replay_ = true;
  return true;
}

double RemoteEstimator::estimate_scalar_replay(Step t) {
  if (t < estimate_step_ || t <= freshest_step_) return estimate(t)(0);  // throws
  Step from = estimate_step_;
  if (needs_replay_) {
    estimate_(0) = freshest_state_(0);
    from = freshest_step_;
    used_step_ = freshest_step_;
    needs_replay_ = false;
  }
  double x = estimate_(0);
  for (Step s = from; s < t; ++s) x = (0.0 + a_ * x) + b_ * scalar_input_at(s);
  estimate_(0) = x;
  estimate_step_ = t;
  return x;
}

Eigen::Map<const Vector> RemoteEstimator::input_at(Step t) const {
  const Step offset = t - first_input_step_;
  if (offset < 0 || offset >= static_cast<Step>(inputs_count_)) {
    return Eigen::Map<const Vector>(zero_input_.data(), zero_input_.size());
  }
  const std::size_t slot = (inputs_head_ + static_cast<std::size_t>(offset)) & (input_slots_ - 1);
  return Eigen::Map<const Vector>(inputs_.data() + slot * static_cast<std::size_t>(B_.cols()),
                                  B_.cols());
}

const Vector& RemoteEstimator::estimate(Step t) {
  if (t < estimate_step_) {
    throw std::logic_error(fmt::format("RemoteEstimator::estimate({}) after estimate({})", t,
                                       estimate_step_));
  }
  if (t <= freshest_step_ && !(t == estimate_step_ && !needs_replay_)) {
    throw std::logic_error(fmt::format(
        "RemoteEstimator::estimate({}): the held update was generated at step {} and cannot "
        "inform the estimate at step {} (paper: nu(t) < t)", t, freshest_step_, t));
  }
  Step from = estimate_step_;
  if (needs_replay_) {
    estimate_ = freshest_state_;
    from = freshest_step_;
    used_step_ = freshest_step_;
    needs_replay_ = false;
  }
  if (scalar_) {
    double x = estimate_(0);
    for (Step s = from; s < t; ++s) x = (0.0 + a_ * x) + b_ * input_at(s)(0);
    estimate_(0) = x;
    estimate_step_ = t;
    return estimate_;
  }
  for (Step s = from; s < t; ++s) {
    scratch_.noalias() = A_ * estimate_;
    scratch_.noalias() += B_ * input_at(s);
    estimate_.swap(scratch_);
  }
  estimate_step_ = t;
  return estimate_;
}

void RemoteEstimator::apply_input(Step t, const Vector& input) {
  record_input(t, input.data(), input.size());
}

void RemoteEstimator::record_input(Step t, const double* input, Eigen::Index size) {
  if (t != estimate_step_) {
    throw std::logic_error(fmt::format(
        "RemoteEstimator::apply_input({}): inputs are recorded for the last estimate's step {}",
        t, estimate_step_));
  }
  if (size != B_.cols()) {
    throw ModelError("input", fmt::format("must have {} entries, has {}", B_.cols(), size));
  }
  if (t < first_input_step_) return;  // before the held update: never replayed
  // Steps skipped since the last recorded input hold u = 0.
  const auto m = static_cast<std::size_t>(B_.cols());
  while (first_input_step_ + static_cast<Step>(inputs_count_) <= t) {
    if (inputs_count_ == input_slots_) {
      // The full ring is [head, slots) followed by [0, head): two block copies.
      std::vector<double> grown(2 * input_slots_ * m, 0.0);
      const auto head = static_cast<std::ptrdiff_t>(inputs_head_ * m);
      const auto whole = static_cast<std::ptrdiff_t>(input_slots_ * m);
      std::copy(inputs_.begin() + head, inputs_.begin() + whole, grown.begin());
      std::copy(inputs_.begin(), inputs_.begin() + head, grown.begin() + (whole - head));
      inputs_ = std::move(grown);
      input_slots_ *= 2;
      inputs_head_ = 0;
    }
    const std::size_t slot = (inputs_head_ + inputs_count_) & (input_slots_ - 1);
    std::fill_n(inputs_.begin() + static_cast<std::ptrdiff_t>(slot * m), m, 0.0);
    ++inputs_count_;
  }
  const std::size_t slot =
      (inputs_head_ + static_cast<std::size_t>(t - first_input_step_)) & (input_slots_ - 1);
  std::copy(input, input + m, inputs_.begin() + static_cast<std::ptrdiff_t>(slot * m));
}

}  // namespace ncsmac
