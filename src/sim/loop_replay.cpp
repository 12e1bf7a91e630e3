#include "ncsmac/sim/loop_replay.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "ncsmac/control/plant.hpp"
#include "ncsmac/core/cpu_features.hpp"

#ifdef NCSMAC_AVX2_PATHS
#include <immintrin.h>
#endif

#include "ncsmac/core/noise_stream_batch.hpp"
#include "ncsmac/sim/simulator.hpp"

namespace ncsmac::sim {
namespace {

// The loops' working set, one array per field (loop k at index k): the state x[t] and the
// estimate x̂[t] of the coming step, the two noise-dependent KPI sums, the constants, the
// step's normal draws.
struct KernelLoops {
  std::vector<double> x, estimate, error_sum, lqg_sum, a, b, f, minus_l, q, r, draws;
};

// Step t of every loop after its draw, ScalarLoopBatch::control's operations in its order (the
// MSE/nMSE and AoI sums apart: they depend on the deliveries only). Records x[t] and u[t] in
// the history rows, leaves x[t+1] and x̂[t+1] (the estimate's usual step; a delivery before
// t + 1 replaces it) in the arrays. Compiled into two kernels: the compiler does four loops
// per instruction in the AVX2 one and two in the portable one (SSE2); each lane is the same
// IEEE operation as the scalar code's, and AVX2 without FMA contracts nothing, so both give
// the same bits (tests/sim/loop_replay_test.cpp runs both). Plain pointers, not KernelLoops:
// through a struct's vectors GCC 12 vectorised neither. True when some |x[t+1]|² is not at
// most `limit` (NaN included).
template <bool kInWindow>
[[gnu::always_inline]] inline bool advance_loops(
    std::size_t n, const double* __restrict draws, double* __restrict xs,
    double* __restrict estimates, double* __restrict error_sums, double* __restrict lqg_sums,
    const double* __restrict a, const double* __restrict b, const double* __restrict f,
    const double* __restrict minus_l, const double* __restrict q, const double* __restrict r,
    double* __restrict state_row, double* __restrict input_row, double limit) {
  for (std::size_t k = 0; k < n; ++k) {
    const double x = xs[k];
    const double estimate = estimates[k];
    const double u = 0.0 + minus_l[k] * estimate;
    if constexpr (kInWindow) {
      const double error = x - estimate;
      error_sums[k] += error * error;
      lqg_sums[k] += (0.0 + (0.0 + q[k] * x) * x) + (0.0 + (0.0 + r[k] * u) * u);
    }
    state_row[k] = x;
    input_row[k] = u;
    const double w = 0.0 + f[k] * draws[k];
    xs[k] = ((0.0 + a[k] * x) + b[k] * u) + w;
    estimates[k] = (0.0 + a[k] * estimate) + b[k] * u;
  }
  bool large = false;
  for (std::size_t k = 0; k < n; ++k) large |= !(xs[k] * xs[k] <= limit);
  return large;
}

// One step's arrays and bound for advance_loops, unpacked into its restrict parameters inside
// each kernel.
struct StepArrays {
  std::size_t n;
  const double* draws;
  double *xs, *estimates, *error_sums, *lqg_sums;
  const double *a, *b, *f, *minus_l, *q, *r;
  double *state_row, *input_row;
  double limit;
};

template <bool kInWindow>
[[gnu::always_inline]] inline bool advance_step(const StepArrays& s) {
  return advance_loops<kInWindow>(s.n, s.draws, s.xs, s.estimates, s.error_sums, s.lqg_sums, s.a,
                                  s.b, s.f, s.minus_l, s.q, s.r, s.state_row, s.input_row, s.limit);
}

#ifdef NCSMAC_AVX2_PATHS
template <bool kInWindow>
[[gnu::target("avx2")]] bool advance_step_avx2(const StepArrays& s) {
  return advance_step<kInWindow>(s);
}
#else
// Without the AVX2 paths the replay's `avx2` is always false (cpu_has_avx2): never called.
template <bool kInWindow>
bool advance_step_avx2(const StepArrays& s) {
  return advance_step<kInWindow>(s);
}
#endif

template <bool kInWindow>
bool advance_step_portable(const StepArrays& s) {
  return advance_step<kInWindow>(s);
}

// Step t of every loop: the normal draws first (each loop from its own stream, four streams
// per instruction where the CPU has AVX2: NoiseStreamBatch), then advance_loops. `arrays`
// points into `loops` (its rows are the step's).
template <bool kInWindow>
bool step_loops(KernelLoops& loops, NoiseStreamBatch& noise, bool avx2, const StepArrays& arrays) {
  noise.normals(loops.draws.data());
  return avx2 ? advance_step_avx2<kInWindow>(arrays) : advance_step_portable<kInWindow>(arrays);
}

// The AoI-driven sums of LoopMetrics::record, each in step order per loop as there; the
// largest AoI as a double (every AoI is a whole number well below 2^53: exact).
struct AgeSums {
  std::vector<double> aoi, mse, nmse, max_aoi;
};

// What the AoI sums read: per loop its error model, its controller's ν (as a step and as a
// double), and for the AVX2 code the address of the model's MSE table (ErrorModel::mse_table,
// grown past every Δ the replay meets) and tr(Σ).
struct AgeArrays {
  std::size_t n;
  const ErrorModel* const* models;
  const Step* fresh;
  const double* fresh_as_double;
  const std::int64_t* table_address;
  const double* noise_trace;
  AgeSums* sums;
};

// Loop k at step t, Δ = t − ν_k, as LoopMetrics::record adds it: Δ, MSE(Δ) and nMSE(Δ) from
// its error model, and the largest Δ.
[[gnu::always_inline]] inline void age_sums_of_loop(const AgeArrays& s, std::size_t k, Step t) {
  const Step age = t - s.fresh[k];
  const double mse = s.models[k]->mse(age);
  const auto age_as_double = static_cast<double>(age);
  AgeSums& sums = *s.sums;
  sums.aoi[k] += age_as_double;
  sums.mse[k] += mse;
  sums.nmse[k] += s.models[k]->nmse_of(mse);
  sums.max_aoi[k] = std::max(sums.max_aoi[k], age_as_double);
}

void age_sums_portable(const AgeArrays& s, Step t) {
  for (std::size_t k = 0; k < s.n; ++k) age_sums_of_loop(s, k, t);
}

#ifdef NCSMAC_AVX2_PATHS
// Four loops per instruction: the same IEEE operation per lane (a gather of each loop's
// MSE(Δ) from its own table, Δ converted exactly as t − ν in doubles, nMSE as
// ErrorModel::nmse_of divides), the loops past the last four as the portable code.
[[gnu::target("avx2")]] void age_sums_avx2(const AgeArrays& s, Step t) {
  const __m256i t4 = _mm256_set1_epi64x(t);
  const __m256d t_as_double = _mm256_set1_pd(static_cast<double>(t));
  const __m256d zero = _mm256_setzero_pd();
  AgeSums& sums = *s.sums;
  const std::size_t whole = s.n / 4 * 4;
  for (std::size_t k = 0; k < whole; k += 4) {
    const __m256i age = _mm256_sub_epi64(t4, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.fresh + k)));
    const __m256i address = _mm256_add_epi64(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.table_address + k)), _mm256_slli_epi64(age, 3));
    const __m256d mse = _mm256_i64gather_pd(static_cast<const double*>(nullptr), address, 1);
    const __m256d age_as_double = _mm256_sub_pd(t_as_double, _mm256_loadu_pd(s.fresh_as_double + k));
    const __m256d trace = _mm256_loadu_pd(s.noise_trace + k);
    const __m256d nmse =
        _mm256_andnot_pd(_mm256_cmp_pd(trace, zero, _CMP_EQ_OQ), _mm256_div_pd(mse, trace));
    _mm256_storeu_pd(&sums.aoi[k], _mm256_add_pd(_mm256_loadu_pd(&sums.aoi[k]), age_as_double));
    _mm256_storeu_pd(&sums.mse[k], _mm256_add_pd(_mm256_loadu_pd(&sums.mse[k]), mse));
    _mm256_storeu_pd(&sums.nmse[k], _mm256_add_pd(_mm256_loadu_pd(&sums.nmse[k]), nmse));
    _mm256_storeu_pd(&sums.max_aoi[k], _mm256_max_pd(_mm256_loadu_pd(&sums.max_aoi[k]), age_as_double));
  }
  for (std::size_t k = whole; k < s.n; ++k) age_sums_of_loop(s, k, t);
}
#else
// Without the AVX2 paths never called (cpu_has_avx2).
void age_sums_avx2(const AgeArrays& s, Step t) { age_sums_portable(s, t); }
#endif

// The largest Δ = t − ν each loop reaches in steps 0 .. step_count − 1, from the deliveries
// as the replay applies them.
std::vector<Step> largest_ages(std::span<const ControllerDelivery> deliveries, std::size_t n,
                               Step step_count) {
  std::vector<Step> fresh(n, 0), largest(n, 0);
  for (const ControllerDelivery& d : deliveries) {
    if (d.before_step >= step_count) break;
    if (d.generated_step <= fresh[d.loop_index]) continue;
    largest[d.loop_index] = std::max(largest[d.loop_index], d.before_step - 1 - fresh[d.loop_index]);
    fresh[d.loop_index] = d.generated_step;
  }
  for (std::size_t k = 0; k < n; ++k) largest[k] = std::max({largest[k], step_count - 1 - fresh[k], Step{0}});
  return largest;
}

}  // namespace

Step replay_history_steps(std::span<const ControllerDelivery> deliveries, std::size_t loop_count) {
  Step history = 1;
  for (const ControllerDelivery& d : deliveries) {
    if (d.generated_step >= d.before_step || d.generated_step < 0 || d.loop_index >= loop_count) return 0;
    history = std::max(history, d.before_step - d.generated_step);
  }
  return history;
}

bool replay_loops(const SimulationConfig& config, std::uint64_t repetition,
                  std::span<const ControllerDelivery> deliveries, Step history_steps,
                  std::span<const ErrorModel* const> error_models, std::span<const TimeNs> phases,
                  const std::atomic<bool>& stop, RunResult& result, ReplayKernel kernel) {
  const std::size_t n = config.loops.size();
  KernelLoops loops;
  // The plant-noise streams, loop k's at k.
  NoiseStreamBatch noise(kernel == ReplayKernel::best ? NoiseStreamBatch::Path::best
                                                      : NoiseStreamBatch::Path::scalar);
  const bool avx2 = kernel == ReplayKernel::best && cpu_has_avx2();
  for (std::size_t i = 0; i < n; ++i) {
    const LoopSetup& setup = config.loops[i];
    const LtiSystem& system = setup.system;
    loops.a.push_back(system.A()(0, 0));
    loops.b.push_back(system.B()(0, 0));
    loops.f.push_back(noise_factor(system.sigma())(0, 0));
    loops.minus_l.push_back(-setup.design.L(0, 0));
    loops.q.push_back(system.Q()(0, 0));
    loops.r.push_back(system.R()(0, 0));
    noise.add(NoiseStream(config.seed, i + 1, repetition));
  }
  // Every array, the history rows too, padded to the batch's lanes with loops that stay at 0
  // (their constants 0, their draws 0): the arithmetic then runs in whole vectors.
  const std::size_t lanes = noise.padded_size();
  for (std::vector<double>* field : {&loops.a, &loops.b, &loops.f, &loops.minus_l, &loops.q, &loops.r}) {
    field->resize(lanes, 0.0);
  }
  for (std::vector<double>* field :
       {&loops.x, &loops.estimate, &loops.error_sum, &loops.lqg_sum, &loops.draws}) {
    field->assign(lanes, 0.0);
  }
  const bool ages = !error_models.empty();
  AgeSums age_sums;
  std::vector<double> freshest_as_double(n, 0.0);
  std::vector<std::int64_t> table_addresses;
  std::vector<double> noise_traces;
  if (ages) {
    for (std::vector<double>* field : {&age_sums.aoi, &age_sums.mse, &age_sums.nmse, &age_sums.max_aoi}) {
      field->assign(n, 0.0);
    }
    // Every table grown first: no lookup below grows one (and moves it).
    const std::vector<Step> largest = largest_ages(deliveries, n, config.step_count);
    for (std::size_t k = 0; k < n; ++k) error_models[k]->mse_table(largest[k]);
    for (std::size_t k = 0; k < n; ++k) {
      table_addresses.push_back(reinterpret_cast<std::int64_t>(error_models[k]->mse_table(0).data()));
      noise_traces.push_back(error_models[k]->noise_trace());
    }
  }
  // x[s] and u[s] of every loop for the last `depth` steps: row s mod depth.
  const auto depth = std::bit_ceil(static_cast<std::size_t>(history_steps) + 1);
  std::vector<double> states(depth * lanes), inputs(depth * lanes);
  std::vector<Step> freshest(n, 0);  // ν of the update each controller holds (x[0] known)
  const AgeArrays age_arrays{n, error_models.data(), freshest.data(), freshest_as_double.data(), table_addresses.data(),
                             noise_traces.data(), &age_sums};
  const double limit = std::min(config.divergence_threshold, std::numeric_limits<double>::max());
  StepArrays arrays{loops.x.size(), loops.draws.data(), loops.x.data(), loops.estimate.data(),
                    loops.error_sum.data(), loops.lqg_sum.data(), loops.a.data(), loops.b.data(),
                    loops.f.data(), loops.minus_l.data(), loops.q.data(), loops.r.data(),
                    nullptr, nullptr, limit};

  result.diverged = false;
  result.divergence.clear();
  auto delivery = deliveries.begin();
  const auto deliveries_end = deliveries.end();
  for (Step t = 0; t < config.step_count; ++t) {
    if (stop.load(std::memory_order_relaxed)) {
      throw SimulationStopped(fmt::format("repetition {} stopped at step {} of {}", repetition,
                                          t + 1, config.step_count));
    }
    // The updates delivered since each loop's step t − 1: x̂[t] replayed from the fresher ones
    // (ScalarLoopBatch::offer_update, then its replay at step t).
    for (; delivery != deliveries_end && delivery->before_step == t; ++delivery) {
      const std::size_t k = delivery->loop_index;
      const Step nu = delivery->generated_step;
      if (nu <= freshest[k]) continue;
      freshest[k] = nu;
      freshest_as_double[k] = static_cast<double>(nu);
      double estimate = states[(static_cast<std::size_t>(nu) & (depth - 1)) * lanes + k];
      for (Step s = nu; s < t; ++s) {
        estimate = (0.0 + loops.a[k] * estimate) +
                   loops.b[k] * inputs[(static_cast<std::size_t>(s) & (depth - 1)) * lanes + k];
      }
      loops.estimate[k] = estimate;
    }
    const bool in_window = config.window.contains(t);
    if (ages && in_window) {
      if (avx2) {
        age_sums_avx2(age_arrays, t);
      } else {
        age_sums_portable(age_arrays, t);
      }
    }
    const std::size_t row = (static_cast<std::size_t>(t) & (depth - 1)) * lanes;
    arrays.state_row = &states[row];
    arrays.input_row = &inputs[row];
    const bool large = in_window ? step_loops<true>(loops, noise, avx2, arrays)
                                 : step_loops<false>(loops, noise, avx2, arrays);
    if (!large) [[likely]] continue;
    // As the event engine's divergence check: of this step's large states the first sampled
    // (the smallest phase, then the lowest index; a phase is below T_s, so every state of an
    // earlier step was sampled before).
    std::size_t first = n;
    for (std::size_t k = 0; k < n; ++k) {
      const double norm_sq = loops.x[k] * loops.x[k];
      if (norm_sq <= limit) continue;
      if (!std::isfinite(norm_sq)) return false;
      if (first == n || (!phases.empty() && phases[k] < phases[first])) first = k;
    }
    if (!result.diverged) {
      result.diverged = true;
      result.divergence = fmt::format("loop {} ({}) diverged at step {}: |x|^2 = {:g}", first + 1,
                                      config.loops[first].class_name, t + 1,
                                      loops.x[first] * loops.x[first]);
    }
  }
  // LoopMetrics' means and network_metrics' mean over loops, in its order.
  const Step first = std::max<Step>(config.window.first, 0);
  const Step last = std::min<Step>(config.window.last, config.step_count - 1);
  const double samples = last >= first ? static_cast<double>(last - first + 1) : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto mean = [&](double sum) { return samples > 0 ? sum / samples : nan; };
  KpiMeans& network = result.network;
  network.mean_estimation_error_sq = 0;
  network.mean_lqg_cost = 0;
  if (ages) network = KpiMeans{};
  for (std::size_t k = 0; k < n; ++k) {
    LoopResult& out = result.loops[k];
    out.class_name = config.loops[k].class_name;
    out.mean_estimation_error_sq = mean(loops.error_sum[k]);
    out.mean_lqg_cost = mean(loops.lqg_sum[k]);
    if (ages) {
      out.mean_aoi = mean(age_sums.aoi[k]);
      out.mean_mse = mean(age_sums.mse[k]);
      out.mean_nmse = mean(age_sums.nmse[k]);
      out.max_aoi = static_cast<Step>(age_sums.max_aoi[k]);
      network.mean_aoi += out.mean_aoi;
      network.mean_mse += out.mean_mse;
      network.mean_nmse += out.mean_nmse;
      network.max_aoi = std::max(network.max_aoi, out.max_aoi);
    }
    network.mean_estimation_error_sq += out.mean_estimation_error_sq;
    network.mean_lqg_cost += out.mean_lqg_cost;
  }
  const auto count = static_cast<double>(n);
  if (ages) {
    network.mean_aoi /= count;
    network.mean_mse /= count;
    network.mean_nmse /= count;
  }
  network.mean_estimation_error_sq /= count;
  network.mean_lqg_cost /= count;
  result.steps_simulated = config.step_count;
  return true;
}

}  // namespace ncsmac::sim
