// The plant of one loop (paper eq. statespace): x[t+1] = A x[t] + B u[t] + w[t] with
// w[t] ~ N(0, Σ) drawn from the loop's own random stream. Σ may be singular: the noise is
// F z with Σ = F Fᵀ from a pivoted LDLᵀ factorisation and z standard normal.
#pragma once

#include "ncsmac/control/lti_system.hpp"
#include "ncsmac/core/noise_stream.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

// F with F Fᵀ = Σ for a symmetric positive semi-definite Σ (diagonal Σ gives F = √Σ).
Matrix noise_factor(const Matrix& sigma);

class Plant {
 public:
  // Starts at step 0 in `initial_state` (n entries; ModelError otherwise).
  Plant(const LtiSystem& system, NoiseStream noise, const Vector& initial_state);

  Step step() const { return step_; }            // t
  const Vector& state() const { return state_; }  // x[t]
  // w[t − 1], the noise drawn by the last advance (zero before the first).
  const Vector& last_noise() const { return noise_; }

  // Applies u[t] (m entries), draws w[t] and moves to x[t+1]. No allocation.
  void advance(const Vector& input);
  // n = m = 1 only (scalar()): advance with u[t] = u, inline, the same arithmetic bit for bit.
  bool scalar() const { return scalar_; }
  void advance_scalar(double u) {
    // As advance(), bit for bit: Eigen's products start from 0 (0.0 + y turns −0 into +0), so
    // w = 0 + F z and x' = ((0 + A x) + B u) + w.
    // z is not kept in standard_normal_: only advance() reads that, after filling it.
    const double z = rng_.normal();
    const double w = 0.0 + f_ * z;
    noise_(0) = w;
    state_(0) = ((0.0 + a_ * state_(0)) + b_ * u) + w;
    ++step_;
  }

 private:
  // What every step reads or writes first, together (a simulator of many loops misses the
  // cache on every line a step touches), then what only the general path needs.
  // n = m = 1: the same arithmetic on plain doubles (Eigen's dynamic-size kernels dominate
  // the cost of a 1×1 step).
  bool scalar_ = false;
  double a_ = 0, b_ = 0, f_ = 0;
  Step step_ = 0;
  NoiseStream rng_;
  Vector state_, noise_;
  Matrix A_, B_, F_;
  Vector next_, standard_normal_;
};

}  // namespace ncsmac
