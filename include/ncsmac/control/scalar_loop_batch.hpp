// Scalar control loops (n = m = 1) stepped from one array of packed records: what a runtime
// that steps many loops at one sampling instant uses instead of one ControlLoop object each.
// Loop k behaves exactly as a ControlLoop built from the same system, design, random stream,
// initial state, window and error model, bit for bit (same operations in the same order: the
// plant of eq. statespace, the remote estimator of eq. estimator with its replay after an
// update, u = −L x̂, the KPIs of eqs. meanAoI, simMSE and simLQG): a runtime may use either.
//
// Each loop keeps its own random stream, so the results do not depend on how loops are
// grouped or ordered. Per loop one record in one array: its state, estimate, constants,
// KPI sums and random stream, and its inputs since the held update ν in a ring of its own
// (8 slots, doubled when full): about 300 bytes and no allocation per loop but the ring.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/control/loop_metrics.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/control/lti_system.hpp"
#include "ncsmac/core/noise_stream.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

class ScalarLoopBatch {
 public:
  // Adds a loop at x[0] = initial_state, which its controller knows (ν(1) = 0), and returns
  // its index (0, 1, ...). ModelError on "system" unless the system is scalar (n = m = 1);
  // std::invalid_argument for a null error model.
  // Room for `count` loops: add() then never moves the array (whose growth would hold the old
  // and the new array at once).
  void reserve(std::size_t count) {
    loops_.reserve(count);
    owners_.reserve(count);
  }
  std::size_t add(const LtiSystem& system, const LqrDesign& design, NoiseStream noise,
                  double initial_state, EvaluationWindow window,
                  std::shared_ptr<const ErrorModel> error_model);
  std::size_t size() const { return loops_.size(); }

  Step step(std::size_t k) const { return loops_[k].step; }  // t
  double sample(std::size_t k) const { return loops_[k].x; }  // x[t]
  // ControlLoop::control for loop k: x̂[t], u[t] = −L x̂[t], the KPIs of step t, x[t+1].
  [[gnu::flatten]] void control(std::size_t k) {
    Loop& loop = loops_[k];
    // The plant's draw first: the normal draw's rare out-of-line path then finds no value of
    // this step to save around it (the stream gives the same number whenever it is drawn).
    const double z = loop.noise.normal();
    const Step t = loop.step;
    const double estimate = estimate_at(loop, t);
    const double u = 0.0 + (-loop.l) * estimate;  // as Eigen's −L x̂, which starts from 0
    loop.input = u;
    record_input(loop.ring, t, u);
    const double x = loop.x;
    const double error = x - estimate;
    LoopStepSample sample;
    sample.age = t - loop.used_step;
    sample.mse = loop.error_model->mse(sample.age);
    sample.nmse = loop.error_model->nmse_of(sample.mse);
    sample.estimation_error_sq = error * error;
    // lqg_stage_cost for 1×1, in its order (each quadratic form's sums start from 0).
    sample.lqg_cost = (0.0 + (0.0 + loop.q * x) * x) + (0.0 + (0.0 + loop.r * u) * u);
    loop.metrics.record(t, sample);
    // The plant, as Plant::advance_scalar: w = 0 + F z, x' = ((0 + A x) + B u) + w.
    const double w = 0.0 + loop.f * z;
    loop.x = ((0.0 + loop.a * x) + loop.b * u) + w;
    loop.step = t + 1;
  }
  // ControlLoop::offer_update: keeps (ν, x[ν]) when fresher than the held update.
  bool offer_update(std::size_t k, Step generated_step, double state);

  double estimate(std::size_t k) const { return loops_[k].estimate; }  // x̂[t], last control()
  double input(std::size_t k) const { return loops_[k].input; }        // u[t], last control()
  Step age(std::size_t k) const { return loops_[k].estimate_step - loops_[k].used_step; }  // Δ[t]
  const LoopMetrics& metrics(std::size_t k) const { return loops_[k].metrics; }

 private:
  // Inputs u[first ..] since the held update: slot j is values[(head + j) & (size − 1)].
  struct InputRing {
    std::vector<double> values = std::vector<double>(8, 0.0);
    std::size_t head = 0;
    std::size_t count = 0;
    Step first = 0;
  };
  static double input_at(const InputRing& ring, Step s) {  // u[s], 0 when not recorded
    const Step offset = s - ring.first;
    if (offset < 0 || offset >= static_cast<Step>(ring.count)) return 0.0;
    return ring.values[(ring.head + static_cast<std::size_t>(offset)) & (ring.values.size() - 1)];
  }
  // One loop: what control() reads and writes, packed (one record per loop, not one array per
  // field: with an array each, every field's base address is one more load per step, and the
  // control step measured 239 instructions against this layout's 204; bench/README.md).
  struct Loop {
    Loop(NoiseStream stream, EvaluationWindow window) : noise(std::move(stream)), metrics(window) {}
    double x = 0, estimate = 0, input = 0;  // x[t], x̂ and u of the last control()
    double a = 0, b = 0, f = 0, l = 0, q = 0, r = 0;
    Step step = 0, estimate_step = 0, freshest_step = 0, used_step = 0;  // t, and ν's
    bool needs_replay = false;
    double freshest_state = 0;  // x[ν]
    const ErrorModel* error_model = nullptr;
    InputRing ring;
    NoiseStream noise;
    LoopMetrics metrics;
  };
  // x̂[t]: one step on from the last estimate with its input (the usual step), or the replay
  // from x[ν] after an update (out of line: once per delivery).
  double estimate_at(Loop& loop, Step t) {
    if (t == loop.estimate_step + 1 && t > loop.freshest_step && !loop.needs_replay) {
      const double x = (0.0 + loop.a * loop.estimate) + loop.b * input_at(loop.ring, loop.estimate_step);
      loop.estimate = x;
      loop.estimate_step = t;
      return x;
    }
    return replay(loop, t);
  }
  static double replay(Loop& loop, Step t);
  // u[t] for the estimate just made at t: the ring's next slot, or zeros for skipped steps
  // first (never in a runtime that calls control() every step), growing the ring when full.
  static void record_input(InputRing& ring, Step t, double u) {
    if (ring.first + static_cast<Step>(ring.count) == t && ring.count < ring.values.size()) {
      ring.values[(ring.head + ring.count) & (ring.values.size() - 1)] = u;
      ++ring.count;
      return;
    }
    record_input_slow(ring, t, u);
  }
  static void record_input_slow(InputRing& ring, Step t, double u);

  std::vector<Loop> loops_;
  std::vector<std::shared_ptr<const ErrorModel>> owners_;  // keeps the loops' models alive
};

}  // namespace ncsmac
