#include "ncsmac/control/error_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ncsmac/control/model_checks.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

constexpr double kNegativeInfinity = -std::numeric_limits<double>::infinity();

// ln(e^a + e^b) without overflow.
double log_add_exp(double a, double b) {
  if (a == kNegativeInfinity) return b;
  if (b == kNegativeInfinity) return a;
  const double high = std::max(a, b);
  return high + std::log1p(std::exp(std::min(a, b) - high));
}

}  // namespace

ErrorModel::ErrorModel(const Matrix& A, const Matrix& sigma)
    : A_(A), covariance_(sigma), scaled_covariance_(sigma), log_scale_(0.0) {
  if (A.rows() == 0 || A.cols() != A.rows()) throw ModelError("A", "must be square and non-empty");
  if (sigma.rows() != A.rows() || sigma.cols() != A.rows()) {
    throw ModelError("sigma", fmt::format("must be {}x{}", A.rows(), A.rows()));
  }
  require_finite("sigma", sigma);
  require_positive_semidefinite("sigma", sigma);
  noise_trace_ = sigma.trace();
  if (!(std::isfinite(noise_trace_) && noise_trace_ >= 0.0)) {
    throw ModelError("sigma", "must have a finite, non-negative trace");
  }
  log_noise_trace_ = noise_trace_ > 0.0 ? std::log(noise_trace_) : kNegativeInfinity;
  const double largest = scaled_covariance_.cwiseAbs().maxCoeff();
  if (largest > 0.0) {
    scaled_covariance_ /= largest;
    log_scale_ = std::log(largest);
  }
  mse_.push_back(0.0);
  log_mse_.push_back(kNegativeInfinity);
}

// The plain table and the logarithmic one grow separately, each when it is asked past its
// end: every run's controllers read MSE(Δ), only the ranking gateways read ln MSE(Δ), and a
// logarithm entry costs three transcendental calls. Each table's recurrence reads only its own
// state, so the entries do not depend on which grew first.
void ErrorModel::grow_plain_to(Step age) const {
  while (static_cast<Step>(mse_.size()) <= age) {
    // The term for d = size: tr(A^{d−1} Σ (A^{d−1})ᵀ), which equals tr((Aᵀ)^{d−1} A^{d−1} Σ).
    const double term =
        plain_overflowed_ ? std::numeric_limits<double>::infinity() : covariance_.trace();
    mse_.push_back(mse_.back() + term);
    if (plain_overflowed_) continue;
    if (A_.rows() == 1) {
      // 1×1: the product below on plain doubles, (a·c)·a as Eigen's coefficient-based
      // product forms it, without its temporaries (two allocations per product).
      const double a = A_(0, 0);
      covariance_(0, 0) = (a * covariance_(0, 0)) * a;
      plain_overflowed_ = !std::isfinite(covariance_(0, 0));
    } else {
      covariance_ = A_ * covariance_ * A_.transpose();
      plain_overflowed_ = !covariance_.allFinite();
    }
  }
}

void ErrorModel::grow_log_to(Step age) const {
  while (static_cast<Step>(log_mse_.size()) <= age) {
    const double scaled_trace = scaled_covariance_.trace();
    const double log_term =
        scaled_trace > 0.0 ? log_scale_ + std::log(scaled_trace) : kNegativeInfinity;
    log_mse_.push_back(log_add_exp(log_mse_.back(), log_term));
    if (A_.rows() == 1) {
      const double a = A_(0, 0);
      scaled_covariance_(0, 0) = (a * scaled_covariance_(0, 0)) * a;
    } else {
      scaled_covariance_ = A_ * scaled_covariance_ * A_.transpose();
    }
    const double largest = scaled_covariance_.cwiseAbs().maxCoeff();
    if (largest > 0.0 && std::isfinite(largest)) {
      scaled_covariance_ /= largest;
      log_scale_ += std::log(largest);
    }
  }
}

double ErrorModel::mse_slow(Step age) const {
  if (age < 0) throw std::out_of_range(fmt::format("ErrorModel: AoI {} < 0", age));
  if (static_cast<std::size_t>(age) >= mse_.size()) grow_plain_to(age);
  return mse_[static_cast<std::size_t>(age)];
}

double ErrorModel::log_mse_slow(Step age) const {
  if (age < 0) throw std::out_of_range(fmt::format("ErrorModel: AoI {} < 0", age));
  if (static_cast<std::size_t>(age) >= log_mse_.size()) grow_log_to(age);
  return log_mse_[static_cast<std::size_t>(age)];
}

}  // namespace ncsmac
