// One feedback loop as the paper runs it, without the network: the plant, the controller's
// remote estimator with the LQR gain, the error model and the KPI accumulator. A runtime
// (simulator, testbed) calls, at each sampling instant t, in the paper's order:
//   x = sample()          x[t], to hand to the loop's radio as a status update (t, x[t])
//   control()             x̂[t] from the freshest update with ν < t, u[t] = −L x̂[t], KPIs,
//                         then the plant moves to x[t+1]
// and offer_update(ν, x[ν]) whenever the gateway forwards an update to the controller.
#pragma once

#include <cmath>
#include <memory>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/control/plant.hpp"
#include "ncsmac/control/remote_estimator.hpp"

namespace ncsmac {

class ControlLoop {
 public:
  // The plant starts at x[0] = initial_state, which the controller knows (ν(1) = 0).
  ControlLoop(const LtiSystem& system, const LqrDesign& design, NoiseStream noise,
              const Vector& initial_state, EvaluationWindow window = {});
  // The same, with the error model of (system.A(), system.sigma(), design's control-cost
  // weight) given: loops of one class can share one table (a lookup depends on A, Σ, M and Δ
  // only, so the values are the same). The first form makes that model itself.
  // Copies of a loop share its model, which is not thread-safe (lookups grow the table).
  ControlLoop(const LtiSystem& system, const LqrDesign& design, NoiseStream noise,
              const Vector& initial_state, EvaluationWindow window,
              std::shared_ptr<const ErrorModel> error_model);

  Step step() const { return plant_.step(); }
  const Vector& sample() const { return plant_.state(); }
  bool offer_update(Step generated_step, const Vector& state) {
    return estimator_.offer(generated_step, state);
  }
  void control() {
    if (scalar_) {
      control_scalar();
    } else {
      control_general();
    }
  }

  const Vector& estimate() const { return estimator_.last_estimate(); }  // x̂[t], last control()
  const Vector& input() const { return input_; }         // u[t] of the last control()
  Step age() const { return estimator_.age(); }           // Δ[t] of the last control()
  const LoopMetrics& metrics() const { return metrics_; }
  const ErrorModel& error_model() const { return *error_model_; }
  // True once the state left the range where its cost is finite (a diverged loop).
  bool diverged() const { return diverged_; }

 private:
  // n = m = 1: inline kernels on plain doubles (RemoteEstimator, Plant, ErrorModel and
  // LoopMetrics fast paths), the same operations in the same order as control_general().
  void control_scalar() {
    const Step t = plant_.step();
    const double estimate = estimator_.estimate_scalar(t);
    const double u = 0.0 + (-l_) * estimate;  // as Eigen's −L x̂, which starts from 0
    input_(0) = u;
    estimator_.apply_input_scalar(t, u);
    const double x = plant_.state()(0);
    const double error = x - estimate;  // not kept in error_: only control_general() reads that
    LoopStepSample sample;
    sample.age = estimator_.age();
    sample.mse = error_model_->mse(sample.age);
    sample.nmse = error_model_->nmse_of(sample.mse);
    sample.estimation_error_sq = error * error;
    // lqg_stage_cost for 1×1, in its order (each quadratic form's sums start from 0).
    sample.lqg_cost = (0.0 + (0.0 + q_ * x) * x) + (0.0 + (0.0 + r_ * u) * u);
    if (!std::isfinite(sample.lqg_cost)) diverged_ = true;
    metrics_.record(t, sample);
    plant_.advance_scalar(u);
  }
  void control_general();

  // What every step touches first, together (a simulator of many loops misses the cache on
  // every line a step touches); the plant and the estimator keep their hot members first too.
  // n = m = 1: control() on plain doubles, the same formulas in the same order, bit for bit.
  bool scalar_ = false;
  bool diverged_ = false;
  double l_ = 0, q_ = 0, r_ = 0;
  std::shared_ptr<const ErrorModel> error_model_;
  LoopMetrics metrics_;
  Vector input_;
  Plant plant_;
  RemoteEstimator estimator_;
  Matrix L_, Q_, R_;
  Vector error_;
};

}  // namespace ncsmac
