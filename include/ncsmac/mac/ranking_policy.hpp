// The parameters of the ranking family of scheduling policies (paper section "MAC Protocols for
// Real-time NCSs"; the policy itself is mac/ranked_policy.hpp): a pure function of per-loop
// plain values,
//   score_i = r_i^ch · f(Δ̃_i)   (channel_aware)      score_i = f(Δ̃_i)   (otherwise)
// with f(Δ) = Δ (age), MSE(Δ) (eq. MSEage), nMSE(Δ) (eq. normalizedMSE) or the control cost
// tr(M Σ(Δ)) (the expected extra LQG cost of an estimate of age Δ; docs/control.md). Presets:
//   wifresh()     max r·Δ̃            eq. wifresh
//   mef(metric)   max f(Δ̃)           eq. mef (the paper's beacon-based MEF; f = MSE or nMSE)
//   pmef(metric)  max r·f(Δ̃)         eq. polmef (the paper's proposal; nMSE by default)
// Scores are compared as logarithms, log r + log f(Δ̃): the MSE of an unstable loop overflows
// a double (A = 1.2 near Δ ≈ 1950) while its logarithm stays finite and keeps the order
// (ncsmac/control/error_model.hpp).
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/step.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/loop_view.hpp"

namespace ncsmac::mac {

enum class RankingMetric {
  age,           // f(Δ) = Δ
  mse,           // f(Δ) = MSE(Δ), raw: loops with a small Σ (the pendulum) starve
  nmse,          // f(Δ) = MSE(Δ) / tr(Σ)
  control_cost,  // f(Δ) = tr(M Σ(Δ)), M = Lᵀ(BᵀPB + R)L: in LQG cost units, comparable
                 // across loops; needs error models made with M
};

// "age", "mse", "nmse", "control_cost".
const char* name(RankingMetric metric);
// The metric of that name, or nullopt.
std::optional<RankingMetric> parse_ranking_metric(std::string_view text);
// "nmse", "mse", "age", "control_cost": every name, for error messages and documentation.
std::string ranking_metric_names();

// ln f(Δ) of an error metric (mse, nmse, control_cost) from the loop's model, as every ranking
// computes it; the age metric needs no model and is not handled here (NaN).
inline double log_error_metric(RankingMetric metric, const ErrorModel& model, Step age) {
  switch (metric) {
    case RankingMetric::mse:
      return model.log_mse(age);
    case RankingMetric::nmse:
      return model.log_nmse(age);
    case RankingMetric::control_cost:
      return model.log_control_cost(age);
    case RankingMetric::age:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

struct RankingPolicy {
  RankingMetric metric = RankingMetric::nmse;
  bool channel_aware = true;

  // log score_i = [channel_aware] log r + log f(Δ̃); −infinity for f = 0 (Δ̃ = 0, a noiseless
  // loop). std::invalid_argument when the metric needs an error model and the view has none;
  // std::logic_error for control_cost when the model was made without M.
  double log_score(const LoopView& view) const;
  // The terms of log_score: log f(Δ̃) (same errors) and [channel_aware] log r (0 otherwise);
  // log_score(view) == log_reliability_term(view) + log_metric(view) when channel_aware, and
  // log_metric(view) otherwise, bit for bit.
  // Inline: MEF's schedule evaluates it for every loop in every slot of a frame.
  double log_metric(const LoopView& view) const {
    switch (metric) {
      case RankingMetric::age:
        return view.estimated_age > 0 ? std::log(static_cast<double>(view.estimated_age))
                                      : -std::numeric_limits<double>::infinity();
      case RankingMetric::mse:
      case RankingMetric::nmse:
      case RankingMetric::control_cost:
        if (view.error_model == nullptr) throw_no_error_model(view);
        return log_error_metric(metric, *view.error_model, view.estimated_age);
    }
    return 0.0;
  }
  double log_reliability_term(const LoopView& view) const;

  friend bool operator==(const RankingPolicy&, const RankingPolicy&) = default;

 private:
  [[noreturn]] void throw_no_error_model(const LoopView& view) const;
};

// eq. wifresh: {age, channel-aware}.
constexpr RankingPolicy wifresh() {
  return {RankingMetric::age, true};
}
// eq. mef: {metric, channel-unaware}.
constexpr RankingPolicy mef(RankingMetric metric = RankingMetric::nmse) {
  return {metric, false};
}
// eq. polmef: {metric, channel-aware}.
constexpr RankingPolicy pmef(RankingMetric metric = RankingMetric::nmse) {
  return {metric, true};
}

// The loop of largest score (argmax); ties, including all scores −infinity, go to the lowest
// loop id, so the choice is deterministic. no_loop for an empty span.
LoopId select(std::span<const LoopView> loops, const RankingPolicy& policy);

// select's rule, one candidate at a time: a NaN score is never preferred (it counts as
// −infinity), and of equal scores the lowest loop id wins.
struct LoopArgmax {
  LoopId best = no_loop;
  double best_score = 0.0;

  void offer(LoopId loop, double score) {
    if (std::isnan(score)) score = -std::numeric_limits<double>::infinity();
    if (best == no_loop || score > best_score || (score == best_score && loop < best)) {
      best = loop;
      best_score = score;
    }
  }
};

}  // namespace ncsmac::mac
