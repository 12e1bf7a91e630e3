#include "ncsmac/mac/polling_gateway.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "ncsmac/mac/gateway_loop_views.hpp"

namespace ncsmac::mac {

namespace {

void check(bool ok, const std::string& problem) {
  if (!ok) throw std::invalid_argument("PollingGateway: " + problem);
}

}  // namespace

PollingGateway::PollingGateway(PollingGatewayConfig config, std::size_t loop_count,
                               DurationNs sample_period,
                               std::vector<const ErrorModel*> error_models)
    : config_(config),
      loop_count_(loop_count),
      error_models_(std::move(error_models)),
      ages_(loop_count, sample_period),
      reliability_(loop_count, config.reliability_window) {
  check(loop_count >= 1 && loop_count <= max_loop_id,
        "loop_count must be in 1..max_loop_id, got " + std::to_string(loop_count));
  check(config_.poll_timeout > 0, "poll_timeout must be > 0 ns");
  check(error_models_.empty() || error_models_.size() == loop_count,
        "give one error model per loop or none");
  if (config_.policy.metric != RankingMetric::age) {
    check(error_models_.size() == loop_count, "the mse and nmse metrics need error models");
    for (const ErrorModel* model : error_models_) {
      check(model != nullptr, "the mse and nmse metrics need an error model for every loop");
    }
  }
}

std::vector<LoopView> PollingGateway::loop_views(TimeNs now) const {
  return gateway_loop_views(now, ages_, reliability_, error_models_);
}

double PollingGateway::log_reliability(std::size_t data, std::size_t polls) {
  if (polls >= log_reliability_.size()) log_reliability_.resize(polls + 1);
  std::vector<double>& row = log_reliability_[polls];
  if (data >= row.size()) row.resize(data + 1, std::numeric_limits<double>::quiet_NaN());
  double& value = row[data];
  if (std::isnan(value)) {
    // As ChannelReliability::reliability and RankingPolicy::log_score compute it.
    value = std::log(static_cast<double>(data + 1) / static_cast<double>(polls + 1));
  }
  return value;
}

double PollingGateway::log_age(Step age) {
  if (age <= 0) return -std::numeric_limits<double>::infinity();
  const auto index = static_cast<std::size_t>(age);
  if (index >= log_age_.size()) {
    log_age_.resize(std::max(index + 1, 2 * log_age_.size()),
                    std::numeric_limits<double>::quiet_NaN());
  }
  double& value = log_age_[index];
  if (std::isnan(value)) value = std::log(static_cast<double>(age));
  return value;
}

LoopId PollingGateway::select_next(TimeNs now) {
  const RankingPolicy& policy = config_.policy;
  if (now < last_select_) {
    // Time went back: let the trackers report it as the views would.
    return select(loop_views(now), policy);
  }
  last_select_ = now;
  if (rank_cache_.size() != loop_count_) rank_cache_.assign(loop_count_, RankCache{});
  const DurationNs period = ages_.sample_period();
  LoopId best = no_loop;
  double best_score = 0.0;
  for (std::size_t i = 0; i < loop_count_; ++i) {
    const auto loop = static_cast<LoopId>(i + 1);
    RankCache& cache = rank_cache_[i];
    bool changed = false;
    if (now >= cache.age_until) {
      // RankingPolicy::log_score of gateway_loop_views' view, term by term.
      const Step age = ages_.estimated_age(loop, now);
      const TimeNs arrival = ages_.freshest_arrival(loop);
      cache.age_until = now < arrival ? arrival + period : arrival + age * period;
      if (policy.metric == RankingMetric::age) {
        cache.log_f = log_age(age);
      } else {
        const ErrorModel* model = error_models_.empty() ? nullptr : error_models_[i];
        if (model == nullptr) {
          const LoopView view{loop, age, 1.0, nullptr};
          return select(std::span<const LoopView>(&view, 1), policy);  // throws as log_score does
        }
        cache.log_f =
            policy.metric == RankingMetric::mse ? model->log_mse(age) : model->log_nmse(age);
      }
      changed = true;
    }
    if (policy.channel_aware && now >= cache.reliability_until) {
      const ChannelReliability::Counts counts = reliability_.counts(loop, now);
      cache.log_r = log_reliability(counts.data, counts.polls);
      cache.reliability_until = reliability_.next_expiry(loop);
      changed = true;
    }
    if (changed) {
      double score = policy.channel_aware ? cache.log_r + cache.log_f : cache.log_f;
      if (std::isnan(score)) score = -std::numeric_limits<double>::infinity();  // never preferred
      cache.score = score;
    }
    const double score = cache.score;
    if (best == no_loop || score > best_score || (score == best_score && loop < best)) {
      best = loop;
      best_score = score;
    }
  }
  return best;
}

void PollingGateway::poll_next(TimeNs now, MacActions& out) {
  polled_loop_ = select_next(now);
  poll_time_ = now;
  reliability_.on_poll_sent(now, polled_loop_);
  if (!rank_cache_.empty())
    rank_cache_[polled_loop_ - 1U].reliability_until = std::numeric_limits<TimeNs>::min();
  out.transmit.push_back(
      Frame{MacHeader{next_sequence_++, gateway_address, node_address(polled_loop_)},
            Poll{polled_loop_}});
  ++polls_sent_;
}

void PollingGateway::start(TimeNs now, MacActions& out) {
  started_ = true;
  poll_next(now, out);
}

void PollingGateway::handle_frame(TimeNs now, const Frame& frame, MacActions& out) {
  const auto* data = std::get_if<Data>(&frame.payload);
  if (data == nullptr || frame.header.destination != gateway_address) return;
  out.deliver.push_back(*data);
  if (data->loop_id == no_loop || data->loop_id > loop_count_) return;
  ages_.on_data(now, data->loop_id, data->generation_step);
  if (!rank_cache_.empty())
    rank_cache_[data->loop_id - 1U].age_until = std::numeric_limits<TimeNs>::min();
  if (!started_ || data->loop_id != polled_loop_) return;
  reliability_.on_data_received(now, data->loop_id);
  if (!rank_cache_.empty()) {
    rank_cache_[data->loop_id - 1U].reliability_until = std::numeric_limits<TimeNs>::min();
  }
  poll_next(now, out);
}

void PollingGateway::handle_timer(TimeNs now, MacActions& out) {
  if (!started_ || now < poll_time_ + config_.poll_timeout) return;
  ++timeouts_;
  poll_next(now, out);
}

std::optional<TimeNs> PollingGateway::next_wakeup() const {
  if (!started_) return std::nullopt;
  return poll_time_ + config_.poll_timeout;
}

}  // namespace ncsmac::mac
