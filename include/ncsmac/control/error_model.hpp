// The estimation error as a function of AoI (paper section "Estimation Error"):
//   MSE(Δ)  = Σ_{d=1..Δ} tr((Aᵀ)^{d−1} A^{d−1} Σ)     (eq. MSEage), MSE(0) = 0,
//   nMSE(Δ) = MSE(Δ) / tr(Σ)                          (eq. normalizedMSE).
// Lookups are O(1) into tables that grow on demand (amortised O(n³) per new Δ).
//
// For an unstable A the values grow like ρ(A)^{2Δ} and overflow a double (A = 1.2 near
// Δ ≈ 1950). mse()/nmse() then return +infinity, while log_mse()/log_nmse() stay finite and
// strictly increasing, so rankings that compare logarithms keep the right order.
//
// Not thread-safe: a lookup may grow the table. Each simulation run owns its models.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "ncsmac/core/linalg.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

class ErrorModel {
 public:
  // A square, Σ symmetric positive semi-definite of the same size (ModelError otherwise).
  ErrorModel(const Matrix& A, const Matrix& sigma);

  // Δ ≥ 0 (std::out_of_range otherwise). Inline for a Δ already in the table (the per-step
  // lookup of every loop).
  double mse(Step age) const {
    if (age >= 0 && static_cast<std::size_t>(age) < mse_.size()) {
      return mse_[static_cast<std::size_t>(age)];
    }
    return mse_slow(age);
  }
  // 0 for every Δ when tr(Σ) = 0: a noiseless loop never loses track of its state.
  double nmse(Step age) const { return nmse_of(mse(age)); }
  // nmse for the value mse(Δ) already looked up.
  double nmse_of(double mse) const { return noise_trace_ == 0.0 ? 0.0 : mse / noise_trace_; }
  // ln MSE(Δ): −infinity at Δ = 0 (and for a noiseless loop), finite otherwise. Inline for a
  // Δ already in the table (the gateways' ranking looks them up on every poll or frame).
  double log_mse(Step age) const {
    if (age >= 0 && static_cast<std::size_t>(age) < log_mse_.size()) {
      return log_mse_[static_cast<std::size_t>(age)];
    }
    return log_mse_slow(age);
  }
  // ln nMSE(Δ) = ln MSE(Δ) − ln tr(Σ); −infinity for every Δ when tr(Σ) = 0.
  double log_nmse(Step age) const {
    if (noise_trace_ == 0.0) return -std::numeric_limits<double>::infinity();
    return log_mse(age) - log_noise_trace_;
  }

  double noise_trace() const { return noise_trace_; }  // tr(Σ) = MSE(1)

 private:
  double mse_slow(Step age) const;      // checks Δ, grows the table
  double log_mse_slow(Step age) const;  // likewise, the table of logarithms
  void grow_plain_to(Step age) const;
  void grow_log_to(Step age) const;

  Matrix A_;
  double noise_trace_;
  double log_noise_trace_;
  // Tables indexed by Δ: plain sums (inf after overflow) and their logarithms.
  mutable std::vector<double> mse_;
  mutable std::vector<double> log_mse_;
  // A^k Σ (A^k)ᵀ for the next term, plain and as e^{log_scale_} · scaled_ (max entry 1).
  mutable Matrix covariance_;
  mutable Matrix scaled_covariance_;
  mutable double log_scale_;
  mutable bool plain_overflowed_ = false;  // covariance_ left the range of a double
};

}  // namespace ncsmac
