// The random-access nodes and their gateway together over an ideal collision channel: a slot
// delivers its data frame if exactly one node transmits in it, nothing otherwise; beacons and
// ACKs are never lost. This checks the composition against the theory the paper quotes.
//
//   time (ms)   10k          10k + 1             10k + 2           10k + 3
//   GW          B if k % 20 = 0  (to all nodes)
//   nodes       slot k: each eligible node sends with probability p
//   channel                  one sender → GW delivers (+ ACK)  ACK → all nodes
//   loops                                                          instant k: Δ[k] recorded,
//                                                                  update of step k → node
//
// So an update of step k − 1 sent in slot k is at the controller by instant k (Δ[k] = 1), and
// each loop succeeds in a slot independently of its past with probability q = p (1 − p)^(N−1):
// Δ at the sampling instants is the age of a geometric renewal process, whose mean is exactly
// 1/q, the paper's eq. AoISA.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "ncsmac/mac/adra_node.hpp"
#include "ncsmac/mac/random_access_gateway.hpp"
#include "ncsmac/mac/slotted_aloha_node.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"
#include "random_access_test_support.hpp"

namespace ncsmac::mac {
namespace {

using testing::slot_ns;
using testing::update;

struct NetworkAoi {
  double mean = 0.0;
  double standard_error = 0.0;  // of the mean, from batch means
};

// Runs `slots` slots and returns the network-wide mean AoI over the sampling instants
// warmup..slots−1, with a standard error from `batches` batch means (the AoI is correlated
// from one step to the next; batches of thousands of steps are nearly independent).
NetworkAoi run(std::vector<std::unique_ptr<NodeMac>>& nodes, RandomAccessGateway& gateway,
               std::uint64_t slots, std::uint64_t warmup, std::uint64_t batches) {
  const std::size_t n = nodes.size();
  std::vector<Step> freshest(n, 0);  // ν at each controller; x[0] is known
  std::vector<double> batch_sums(batches, 0.0);
  const std::uint64_t batch_length = (slots - warmup) / batches;
  MacActions gateway_out;
  gateway.start(0, gateway_out);
  for (std::uint64_t k = 0; k < slots; ++k) {
    const TimeNs start = static_cast<TimeNs>(k) * slot_ns;
    if (gateway.next_wakeup() == start) gateway.handle_timer(start, gateway_out);
    for (const Frame& frame : gateway_out.transmit) {
      for (auto& node : nodes) {
        MacActions ignored;
        node->handle_frame(start, frame, ignored);
      }
    }
    gateway_out.clear();
    std::vector<Frame> sent;
    for (auto& node : nodes) {
      MacActions out;
      if (node->next_wakeup() == start) node->handle_timer(start, out);
      sent.insert(sent.end(), out.transmit.begin(), out.transmit.end());
    }
    if (sent.size() == 1) {
      gateway.handle_frame(start + kMillisecond, sent[0], gateway_out);
      for (const Data& data : gateway_out.deliver) {
        Step& nu = freshest[data.loop_id - 1U];
        nu = std::max(nu, data.generation_step);
      }
      for (const Frame& ack : gateway_out.transmit) {
        for (auto& node : nodes) {
          MacActions ignored;
          node->handle_frame(start + 2 * kMillisecond, ack, ignored);
        }
      }
      gateway_out.clear();
    }
    const auto step = static_cast<Step>(k);
    if (k >= warmup && (k - warmup) / batch_length < batches) {
      for (std::size_t i = 0; i < n; ++i) {
        batch_sums[(k - warmup) / batch_length] += static_cast<double>(step - freshest[i]);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      MacActions out;
      nodes[i]->handle_update(start + 3 * kMillisecond,
                              update(nodes[i]->loop(), step, static_cast<std::uint32_t>(k)), out);
    }
  }
  NetworkAoi result;
  std::vector<double> means;
  for (const double sum : batch_sums) {
    means.push_back(sum / static_cast<double>(batch_length * n));
    result.mean += means.back() / static_cast<double>(batches);
  }
  double squares = 0.0;
  for (const double m : means) squares += (m - result.mean) * (m - result.mean);
  result.standard_error =
      std::sqrt(squares / static_cast<double>(batches - 1) / static_cast<double>(batches));
  return result;
}

constexpr int loop_count = 5;
constexpr std::uint64_t slots = 201'000;
constexpr std::uint64_t warmup = 1'000;
constexpr std::uint64_t batches = 20;

// 200 000 instants × 5 loops; the batch-means standard error is about 0.3% of the mean (0.04
// with this seed), and a correct implementation misses 1/q by more than 5 of them with
// negligible probability, while a bias of 2% would show.
TEST(RandomAccessNetwork, SlottedAlohaMeetsTheTheoreticalMeanAoi) {
  const double p = theory::slotted_aloha_optimal_p(loop_count);
  std::vector<std::unique_ptr<NodeMac>> nodes;
  for (LoopId loop = 1; loop <= loop_count; ++loop) {
    nodes.push_back(
        std::make_unique<SlottedAlohaNode>(loop, SlottedAlohaNodeConfig{p, QueueDiscipline::lcfs},
                                           RandomStream(2026, StreamPurpose::mac_node, loop)));
  }
  RandomAccessGateway gateway(slotted_aloha_gateway_config(loop_count));
  const NetworkAoi aoi = run(nodes, gateway, slots, warmup, batches);
  const double theory = 1.0 / (p * std::pow(1.0 - p, loop_count - 1));  // 12.21 at N = 5
  EXPECT_LT(aoi.standard_error, 0.01 * theory);
  EXPECT_NEAR(aoi.mean, theory, 5.0 * aoi.standard_error);
}

// Chen, Gu, Liew's mean-field approximation of ADRA's mean AoI for threshold δ and access
// probability p (paper eq. for Δ̄_ADRA; q is the largest fixed point, iterated from 1).
double adra_theory(int delta, double p, int n) {
  const double d = delta;
  double q = 1.0;
  for (int k = 0; k < 10'000; ++k) q = std::pow(1.0 - p / (d * p * q + 1.0 - p * q), n - 1);
  return d / 2.0 + 1.0 / (p * q) - d / (2.0 * (d * p * q + 1.0 - p * q));
}

// The theory's threshold applies to the AoI at the start of a slot, Δ[k − 1] = s − ν_ack; the
// node's Δ̂ = (s + 1) − ν_ack is one more, so age_threshold_delta = δ acts like the theory's
// δ − 1. With δ = 5, p = 0.3: theory at δ − 1 = 4 gives 9.82, at 5 it gives 9.03 (8% less);
// the approximation itself is within 1% of this ideal channel here, and 5 batch-means standard
// errors add about 2%. The paper's claim holds too: ADRA beats SA's optimum (12.2 at N = 5).
TEST(RandomAccessNetwork, AdraFollowsTheTheoryWithThresholdShiftedByOne) {
  constexpr int delta = 5;
  constexpr double p = 0.3;
  std::vector<std::unique_ptr<NodeMac>> nodes;
  for (LoopId loop = 1; loop <= loop_count; ++loop) {
    AdraNodeConfig config;
    config.age_threshold_delta = delta;
    config.access_probability = p;
    config.initial_age_offset_steps = loop - 1;  // staggered starting ages
    nodes.push_back(std::make_unique<AdraNode>(loop, config,
                                               RandomStream(2026, StreamPurpose::mac_node, loop)));
  }
  RandomAccessGateway gateway(adra_gateway_config(loop_count));
  const NetworkAoi aoi = run(nodes, gateway, slots, warmup, batches);
  const double theory = adra_theory(delta - 1, p, loop_count);
  EXPECT_NEAR(aoi.mean, theory, 0.01 * theory + 5.0 * aoi.standard_error);
  const double p_sa = theory::slotted_aloha_optimal_p(loop_count);
  const double sa_theory = 1.0 / (p_sa * std::pow(1.0 - p_sa, loop_count - 1));
  EXPECT_LT(aoi.mean + 5.0 * aoi.standard_error, sa_theory);
}

}  // namespace
}  // namespace ncsmac::mac
