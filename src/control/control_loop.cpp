#include "ncsmac/control/control_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace ncsmac {

ControlLoop::ControlLoop(const LtiSystem& system, const LqrDesign& design, NoiseStream noise,
                         const Vector& initial_state, EvaluationWindow window)
    : ControlLoop(system, design, noise, initial_state, window,
                  std::make_shared<const ErrorModel>(system.A(), system.sigma(),
                                                     design.control_cost_weight)) {}

ControlLoop::ControlLoop(const LtiSystem& system, const LqrDesign& design, NoiseStream noise,
                         const Vector& initial_state, EvaluationWindow window,
                         std::shared_ptr<const ErrorModel> error_model)
    : error_model_(std::move(error_model)),
      metrics_(window),
      input_(Vector::Zero(system.input_dim())),
      plant_(system, noise, initial_state),
      estimator_(system.A(), system.B(), 0, initial_state),
      L_(design.L),
      Q_(system.Q()),
      R_(system.R()),
      error_(system.state_dim()) {
  if (!error_model_) throw std::invalid_argument("ControlLoop: the error model must not be null");
  if (system.state_dim() == 1 && system.input_dim() == 1) {
    scalar_ = true;
    l_ = L_(0, 0);
    q_ = Q_(0, 0);
    r_ = R_(0, 0);
  }
}

void ControlLoop::control_general() {
  const Step t = plant_.step();
  const Vector& estimate = estimator_.estimate(t);
  input_.noalias() = -L_ * estimate;
  estimator_.apply_input(t, input_);
  error_ = plant_.state() - estimate;
  LoopStepSample sample;
  sample.age = estimator_.age();
  sample.mse = error_model_->mse(sample.age);
  sample.nmse = error_model_->nmse(sample.age);
  sample.estimation_error_sq = error_.squaredNorm();
  sample.lqg_cost = lqg_stage_cost(Q_, R_, plant_.state(), input_);
  if (!std::isfinite(sample.lqg_cost)) diverged_ = true;
  metrics_.record(t, sample);
  plant_.advance(input_);
}

}  // namespace ncsmac
