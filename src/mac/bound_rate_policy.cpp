#include "ncsmac/mac/bound_rate_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ncsmac/theory/scheduling_bound.hpp"

namespace ncsmac::mac {
namespace {

constexpr std::size_t kLongestTable = std::size_t{1} << 16;
constexpr double kEstimateTolerance = 0.1;  // relative move of r^ch that remakes the rates

double success_probability(const LoopView& view) {
  return std::min(view.reliability, 1.0);
}

// f(Δ) of the loop of `view` under `metric`, plain (not logarithmic): the bound sums it.
double metric_at(RankingMetric metric, const LoopView& view, Step age) {
  switch (metric) {
    case RankingMetric::age:
      return static_cast<double>(age);
    case RankingMetric::mse:
    case RankingMetric::nmse:
    case RankingMetric::control_cost:
      break;
  }
  if (view.error_model == nullptr) {
    throw std::invalid_argument("bound_rate policy: loop " + std::to_string(view.loop) +
                                " has no error model; the metric " + name(metric) +
                                " needs one");
  }
  const ErrorModel& model = *view.error_model;  // control_cost: std::logic_error without M
  if (metric == RankingMetric::mse) return model.mse(age);
  if (metric == RankingMetric::nmse) return model.nmse(age);
  return model.control_cost(age);
}

// One table per distinct (error model, success probability): the loops of a class share it.
struct Group {
  const ErrorModel* model;
  double q;
  const LoopView* first;  // a view of the group, to look the metric up with
  std::size_t copies = 0;
};

}  // namespace

void BoundRatePolicy::compute_rates(std::span<const LoopView> loops) {
  std::vector<Group> groups;
  std::vector<std::size_t> group_of(loops.size());
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const LoopView& view = loops[i];
    const ErrorModel* model = metric_ == RankingMetric::age ? nullptr : view.error_model;
    const double q = success_probability(view);
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.model == model && g.q == q; });
    if (it == groups.end()) {
      groups.push_back(Group{model, q, &view, 0});
      it = groups.end() - 1;
    }
    ++it->copies;
    group_of[i] = static_cast<std::size_t>(it - groups.begin());
  }

  std::size_t ages = std::min(8 * loops.size() + 64, kLongestTable);
  std::vector<theory::BoundLoop> tables(groups.size());
  theory::SchedulingBound bound;
  for (;;) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<double>& f = tables[g].metric_by_age;
      tables[g].success_probability = groups[g].q;
      tables[g].copies = groups[g].copies;
      for (std::size_t age = f.size() + 1; age <= ages; ++age) {
        const double value = metric_at(metric_, *groups[g].first, static_cast<Step>(age));
        if (!std::isfinite(value)) break;  // overflowed: the table ends (still a valid bound)
        f.push_back(value);
      }
    }
    bound = theory::scheduling_lower_bound(tables);
    if (ages >= kLongestTable) break;
    // A longer table can only give a starved loop a rate when its table is not cut by an
    // overflow and its metric still grows.
    bool longer_helps = false;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::vector<double>& f = tables[g].metric_by_age;
      longer_helps = longer_helps ||
                     (bound.delivery_rates[g] == 0.0 && f.size() == ages && f.back() > f.front());
    }
    if (!longer_helps) break;
    ages = std::min(2 * ages, kLongestTable);
  }

  rates_.resize(loops.size());
  log_rates_.resize(loops.size());
  reliabilities_.resize(loops.size());
  for (std::size_t i = 0; i < loops.size(); ++i) {
    rates_[i] = bound.delivery_rates[group_of[i]];
    log_rates_[i] = rates_[i] > 0.0 ? std::log(rates_[i]) : -std::numeric_limits<double>::infinity();
    reliabilities_[i] = success_probability(loops[i]);
  }
}

bool BoundRatePolicy::estimates_moved(std::span<const LoopView> loops) const {
  for (std::size_t i = 0; i < loops.size(); ++i) {
    if (std::abs(success_probability(loops[i]) - reliabilities_[i]) >
        kEstimateTolerance * reliabilities_[i]) {
      return true;
    }
  }
  return false;
}

LoopId BoundRatePolicy::select([[maybe_unused]] TimeNs now, std::uint64_t grant,
                               std::span<const LoopView> loops) {
  if (loops.empty()) return no_loop;
  if (rates_.size() != loops.size()) {
    compute_rates(loops);
    next_check_grant_ = grant + loops.size();
  } else if (grant >= next_check_grant_) {
    if (estimates_moved(loops)) compute_rates(loops);
    next_check_grant_ = grant + loops.size();
  }
  LoopArgmax argmax;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const LoopView& view = loops[i];
    const double log_age = view.estimated_age > 0
                               ? std::log(static_cast<double>(view.estimated_age))
                               : -std::numeric_limits<double>::infinity();
    argmax.offer(view.loop, log_rates_[i] + log_age);
  }
  return argmax.best;
}

}  // namespace ncsmac::mac
