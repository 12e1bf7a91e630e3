#include "ncsmac/control/loop_metrics.hpp"

#include <limits>

namespace ncsmac {

namespace {

// vᵀ W v without a temporary (this runs once per loop and step).
double quadratic_form(const Matrix& W, const Vector& v) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    double column = 0.0;
    for (Eigen::Index i = 0; i < v.size(); ++i) column += W(i, j) * v(i);
    sum += column * v(j);
  }
  return sum;
}

}  // namespace

double lqg_stage_cost(const Matrix& Q, const Matrix& R, const Vector& x, const Vector& u) {
  return quadratic_form(Q, x) + quadratic_form(R, u);
}

double LoopMetrics::mean(double sum) const {
  if (samples_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return sum / static_cast<double>(samples_);
}

KpiMeans network_metrics(std::span<const LoopMetrics> loops) {
  KpiMeans network;
  if (loops.empty()) return network;
  for (const LoopMetrics& loop : loops) {
    network.mean_aoi += loop.mean_aoi();
    network.mean_mse += loop.mean_mse();
    network.mean_nmse += loop.mean_nmse();
    network.mean_estimation_error_sq += loop.mean_estimation_error_sq();
    network.mean_lqg_cost += loop.mean_lqg_cost();
    network.max_aoi = std::max(network.max_aoi, loop.max_aoi());
  }
  const auto n = static_cast<double>(loops.size());
  network.mean_aoi /= n;
  network.mean_mse /= n;
  network.mean_nmse /= n;
  network.mean_estimation_error_sq /= n;
  network.mean_lqg_cost /= n;
  return network;
}

}  // namespace ncsmac
