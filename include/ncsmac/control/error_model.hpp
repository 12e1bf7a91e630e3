// The estimation error as a function of AoI (paper section "Estimation Error"):
//   MSE(Δ)  = Σ_{d=1..Δ} tr((Aᵀ)^{d−1} A^{d−1} Σ)     (eq. MSEage), MSE(0) = 0,
//   nMSE(Δ) = MSE(Δ) / tr(Σ)                          (eq. normalizedMSE),
// and, when given the LQR's weight M = Lᵀ(BᵀPB + R)L (control/lqr.hpp), the control cost
//   C(Δ) = tr(M Σ(Δ)),  Σ(Δ) = Σ_{d=1..Δ} A^{d−1} Σ (A^{d−1})ᵀ,
// the expected extra LQG stage cost of certainty-equivalent control with a state estimate of
// age Δ (docs/control.md derives it; MSE(Δ) = tr Σ(Δ) is the case M = I).
// Lookups are O(1) into tables that grow on demand (amortised O(n³) per new Δ).
//
// For an unstable A the values grow like ρ(A)^{2Δ} and overflow a double (A = 1.2 near
// Δ ≈ 1950). mse()/nmse()/control_cost() then return +infinity, while the log_ lookups stay
// finite and increasing, so rankings that compare logarithms keep the right order.
//
// Not thread-safe: a lookup may grow the table. Each simulation run owns its models.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "ncsmac/core/linalg.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

class ErrorModel {
 public:
  // A square, Σ symmetric positive semi-definite of the same size (ModelError otherwise).
  ErrorModel(const Matrix& A, const Matrix& sigma);
  // The same with the control cost's weight M (n×n, symmetric positive semi-definite;
  // ModelError on "control_cost_weight" otherwise).
  ErrorModel(const Matrix& A, const Matrix& sigma, const Matrix& control_cost_weight);

  // Δ ≥ 0 (std::out_of_range otherwise). Inline for a Δ already in the table (the per-step
  // lookup of every loop).
  double mse(Step age) const {
    if (age >= 0 && static_cast<std::size_t>(age) < mse_.plain.size()) {
      return mse_.plain[static_cast<std::size_t>(age)];
    }
    return mse_slow(age);
  }
  // MSE(Δ) for Δ = 0 .. age, the table grown to `age` first: mse(Δ) is its entry Δ. For a
  // caller that reads many Δ at once; valid until a larger Δ grows the table.
  std::span<const double> mse_table(Step age) const {
    mse(age);
    return mse_.plain;
  }
  // 0 for every Δ when tr(Σ) = 0: a noiseless loop never loses track of its state.
  double nmse(Step age) const { return nmse_of(mse(age)); }
  // nmse for the value mse(Δ) already looked up.
  double nmse_of(double mse) const { return noise_trace_ == 0.0 ? 0.0 : mse / noise_trace_; }
  // ln MSE(Δ): −infinity at Δ = 0 (and for a noiseless loop), finite otherwise. Inline for a
  // Δ already in the table (the gateways' ranking looks them up on every poll or frame).
  double log_mse(Step age) const {
    if (age >= 0 && static_cast<std::size_t>(age) < mse_.log.size()) {
      return mse_.log[static_cast<std::size_t>(age)];
    }
    return log_mse_slow(age);
  }
  // ln nMSE(Δ) = ln MSE(Δ) − ln tr(Σ); −infinity for every Δ when tr(Σ) = 0.
  double log_nmse(Step age) const {
    if (noise_trace_ == 0.0) return -std::numeric_limits<double>::infinity();
    return log_mse(age) - log_noise_trace_;
  }

  double noise_trace() const { return noise_trace_; }  // tr(Σ) = MSE(1)

  // Whether the model was given M: control_cost() and log_control_cost() need it.
  bool has_control_cost() const { return cost_.has_value(); }
  // C(Δ) = tr(M Σ(Δ)), C(0) = 0; Δ ≥ 0 (std::out_of_range otherwise), std::logic_error
  // without M. Inline for a Δ already in the table (the gateways' ranking).
  double control_cost(Step age) const {
    if (cost_ && age >= 0 && static_cast<std::size_t>(age) < cost_->plain.size()) {
      return cost_->plain[static_cast<std::size_t>(age)];
    }
    return control_cost_slow(age);
  }
  // ln C(Δ): −infinity at Δ = 0 and when M Σ(Δ) has zero trace (a loop whose error costs
  // nothing), finite otherwise; errors as control_cost().
  double log_control_cost(Step age) const {
    if (cost_ && age >= 0 && static_cast<std::size_t>(age) < cost_->log.size()) {
      return cost_->log[static_cast<std::size_t>(age)];
    }
    return log_control_cost_slow(age);
  }
  // M; std::logic_error without it.
  const Matrix& control_cost_weight() const;

 private:
  // One table pair: Σ_{d=1..Δ} tr(W A^{d−1} Σ (A^{d−1})ᵀ), plain (inf after overflow) and as
  // logarithms, for W = I (the MSE: an empty `weight`) or W = M (the control cost). The plain
  // table and the logarithmic one grow separately, each when it is asked past its end: every
  // run's controllers read MSE(Δ), only the ranking gateways read logarithms, and a logarithm
  // entry costs three transcendental calls. Each table's recurrence reads only its own state,
  // so the entries do not depend on which grew first.
  struct Series {
    Series(const Matrix& sigma, Matrix weight_matrix);
    void grow_plain_to(const Matrix& A, Step age);
    void grow_log_to(const Matrix& A, Step age);
    double trace_of(const Matrix& covariance) const;  // tr(W · covariance)

    Matrix weight;  // empty: the identity
    std::vector<double> plain;
    std::vector<double> log;
    // A^k Σ (A^k)ᵀ for the next term, plain and as e^{log_scale} · scaled (max entry 1).
    Matrix covariance;
    Matrix scaled_covariance;
    double log_scale = 0.0;
    bool plain_overflowed = false;  // covariance left the range of a double
  };

  double mse_slow(Step age) const;      // checks Δ, grows the table
  double log_mse_slow(Step age) const;  // likewise, the table of logarithms
  double control_cost_slow(Step age) const;
  double log_control_cost_slow(Step age) const;
  const Series& cost_series(const char* what) const;  // std::logic_error without M

  Matrix A_;
  double noise_trace_;
  double log_noise_trace_;
  mutable Series mse_;
  mutable std::optional<Series> cost_;
};

}  // namespace ncsmac
