#include "ncsmac/control/error_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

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

// Σ after the constructor's checks, so that the tables are set up from a valid one.
const Matrix& checked_sigma(const Matrix& A, const Matrix& sigma) {
  if (A.rows() == 0 || A.cols() != A.rows()) throw ModelError("A", "must be square and non-empty");
  if (sigma.rows() != A.rows() || sigma.cols() != A.rows()) {
    throw ModelError("sigma", fmt::format("must be {}x{}", A.rows(), A.rows()));
  }
  require_finite("sigma", sigma);
  require_positive_semidefinite("sigma", sigma);
  return sigma;
}

}  // namespace

ErrorModel::Series::Series(const Matrix& sigma, Matrix weight_matrix)
    : weight(std::move(weight_matrix)), covariance(sigma), scaled_covariance(sigma) {
  const double largest = scaled_covariance.cwiseAbs().maxCoeff();
  if (largest > 0.0) {
    scaled_covariance /= largest;
    log_scale = std::log(largest);
  }
  plain.push_back(0.0);
  log.push_back(kNegativeInfinity);
}

double ErrorModel::Series::trace_of(const Matrix& c) const {
  if (weight.size() == 0) return c.trace();
  // tr(W C) = Σ_ij W_ij C_ji.
  return weight.cwiseProduct(c.transpose()).sum();
}

void ErrorModel::Series::grow_plain_to(const Matrix& A, Step age) {
  while (static_cast<Step>(plain.size()) <= age) {
    // The term for d = size: tr(W A^{d−1} Σ (A^{d−1})ᵀ); for W = I it equals
    // tr((Aᵀ)^{d−1} A^{d−1} Σ).
    const double term =
        plain_overflowed ? std::numeric_limits<double>::infinity() : trace_of(covariance);
    plain.push_back(plain.back() + term);
    if (plain_overflowed) continue;
    if (A.rows() == 1) {
      // 1×1: the product below on plain doubles, (a·c)·a as Eigen's coefficient-based
      // product forms it, without its temporaries (two allocations per product).
      const double a = A(0, 0);
      covariance(0, 0) = (a * covariance(0, 0)) * a;
      plain_overflowed = !std::isfinite(covariance(0, 0));
    } else {
      covariance = A * covariance * A.transpose();
      plain_overflowed = !covariance.allFinite();
    }
  }
}

void ErrorModel::Series::grow_log_to(const Matrix& A, Step age) {
  while (static_cast<Step>(log.size()) <= age) {
    const double scaled_trace = trace_of(scaled_covariance);
    const double log_term =
        scaled_trace > 0.0 ? log_scale + std::log(scaled_trace) : kNegativeInfinity;
    log.push_back(log_add_exp(log.back(), log_term));
    if (A.rows() == 1) {
      const double a = A(0, 0);
      scaled_covariance(0, 0) = (a * scaled_covariance(0, 0)) * a;
    } else {
      scaled_covariance = A * scaled_covariance * A.transpose();
    }
    const double largest = scaled_covariance.cwiseAbs().maxCoeff();
    if (largest > 0.0 && std::isfinite(largest)) {
      scaled_covariance /= largest;
      log_scale += std::log(largest);
    }
  }
}

ErrorModel::ErrorModel(const Matrix& A, const Matrix& sigma)
    : A_(A), mse_(checked_sigma(A, sigma), Matrix()) {
  noise_trace_ = sigma.trace();
  if (!(std::isfinite(noise_trace_) && noise_trace_ >= 0.0)) {
    throw ModelError("sigma", "must have a finite, non-negative trace");
  }
  log_noise_trace_ = noise_trace_ > 0.0 ? std::log(noise_trace_) : kNegativeInfinity;
}

ErrorModel::ErrorModel(const Matrix& A, const Matrix& sigma, const Matrix& control_cost_weight)
    : ErrorModel(A, sigma) {
  require_shape("control_cost_weight", control_cost_weight, A.rows(), A.rows());
  require_finite("control_cost_weight", control_cost_weight);
  require_symmetric("control_cost_weight", control_cost_weight);
  require_positive_semidefinite("control_cost_weight", control_cost_weight);
  cost_.emplace(sigma, control_cost_weight);
}

double ErrorModel::mse_slow(Step age) const {
  if (age < 0) throw std::out_of_range(fmt::format("ErrorModel: AoI {} < 0", age));
  mse_.grow_plain_to(A_, age);
  return mse_.plain[static_cast<std::size_t>(age)];
}

double ErrorModel::log_mse_slow(Step age) const {
  if (age < 0) throw std::out_of_range(fmt::format("ErrorModel: AoI {} < 0", age));
  mse_.grow_log_to(A_, age);
  return mse_.log[static_cast<std::size_t>(age)];
}

const ErrorModel::Series& ErrorModel::cost_series(const char* what) const {
  if (!cost_) {
    throw std::logic_error(fmt::format(
        "ErrorModel: {} needs the control-cost weight M = L^T (B^T P B + R) L; this model "
        "was made without it",
        what));
  }
  return *cost_;
}

const Matrix& ErrorModel::control_cost_weight() const {
  return cost_series("control_cost_weight").weight;
}

double ErrorModel::control_cost_slow(Step age) const {
  cost_series("control_cost");
  if (age < 0) throw std::out_of_range(fmt::format("ErrorModel: AoI {} < 0", age));
  cost_->grow_plain_to(A_, age);
  return cost_->plain[static_cast<std::size_t>(age)];
}

double ErrorModel::log_control_cost_slow(Step age) const {
  cost_series("log_control_cost");
  if (age < 0) throw std::out_of_range(fmt::format("ErrorModel: AoI {} < 0", age));
  cost_->grow_log_to(A_, age);
  return cost_->log[static_cast<std::size_t>(age)];
}

}  // namespace ncsmac
