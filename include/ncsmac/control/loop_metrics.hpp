// KPI accumulators over an evaluation window (paper section "Experimental Results"): mean
// AoI (eq. meanAoI), mean MSE and nMSE from the AoI (eq. simMSE), the empirical squared
// estimation error ‖x − x̂‖², and the LQG cost xᵀQx + uᵀRu (eq. simLQG), per loop; the
// network-wide value is the mean over loops, 1/(N·T) Σ_i Σ_t, as in the paper.
#pragma once

#include <algorithm>
#include <span>

#include "ncsmac/control/kpi_means.hpp"
#include "ncsmac/core/linalg.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

// Inclusive range of steps that count; the paper evaluates t = 501..2500 of 3000.
struct EvaluationWindow {
  Step first = 501;
  Step last = 2500;
  bool contains(Step t) const { return t >= first && t <= last; }
  Step length() const { return last >= first ? last - first + 1 : 0; }
};

// What one loop contributes at step t.
struct LoopStepSample {
  Step age = 0;                 // Δ[t], sampling periods
  double mse = 0;               // MSE(Δ[t])
  double nmse = 0;              // nMSE(Δ[t])
  double estimation_error_sq = 0;  // ‖x[t] − x̂[t]‖²
  double lqg_cost = 0;          // x[t]ᵀQx[t] + u[t]ᵀRu[t]
};

// xᵀ Q x + uᵀ R u, the stage cost of eq. lqg_cost.
double lqg_stage_cost(const Matrix& Q, const Matrix& R, const Vector& x, const Vector& u);

class LoopMetrics {
 public:
  explicit LoopMetrics(EvaluationWindow window = {}) : window_(window) {}

  // Adds the sample when t lies in the window; ignores it otherwise.
  void record(Step t, const LoopStepSample& sample) {
    if (!window_.contains(t)) return;
    ++samples_;
    aoi_sum_ += static_cast<double>(sample.age);
    mse_sum_ += sample.mse;
    nmse_sum_ += sample.nmse;
    error_sum_ += sample.estimation_error_sq;
    lqg_sum_ += sample.lqg_cost;
    max_aoi_ = std::max(max_aoi_, sample.age);
  }

  Step samples() const { return samples_; }
  // Means over the recorded samples; NaN when none was recorded.
  double mean_aoi() const { return mean(aoi_sum_); }
  double mean_mse() const { return mean(mse_sum_); }
  double mean_nmse() const { return mean(nmse_sum_); }
  double mean_estimation_error_sq() const { return mean(error_sum_); }
  double mean_lqg_cost() const { return mean(lqg_sum_); }
  Step max_aoi() const { return max_aoi_; }
  KpiMeans means() const {
    return {mean_aoi(), mean_mse(), mean_nmse(), mean_estimation_error_sq(), mean_lqg_cost(),
            max_aoi_};
  }
  const EvaluationWindow& window() const { return window_; }

 private:
  double mean(double sum) const;

  EvaluationWindow window_;
  Step samples_ = 0;
  double aoi_sum_ = 0, mse_sum_ = 0, nmse_sum_ = 0, error_sum_ = 0, lqg_sum_ = 0;
  Step max_aoi_ = 0;
};

// The network-wide means: each loop weighs equally (the loops share one window); max_aoi is
// the largest of any loop.
KpiMeans network_metrics(std::span<const LoopMetrics> loops);

}  // namespace ncsmac
