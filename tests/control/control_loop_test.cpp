// Tests for src/control/control_loop.cpp: one loop run in the paper's order (sample, offer
// updates, control), its KPIs, the agreement of the MSE model (eq. MSEage) with the
// empirical squared estimation error, and reproducibility from per-loop random streams.
#include "ncsmac/control/control_loop.hpp"

#include <cmath>
#include <deque>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "ncsmac/control/loop_catalogue.hpp"
#include "ncsmac/core/random_stream.hpp"

namespace ncsmac {
namespace {

constexpr std::uint64_t kSeed = 99;

struct Designed {
  LtiSystem system;
  LqrDesign design;
};

Designed designed(const std::string& name) {
  LtiSystem system = builtin_loop_class(name).system;
  LqrDesign design = design_lqr(system);
  return {std::move(system), std::move(design)};
}

Vector initial_state_for(const LtiSystem& system) {
  return Vector::Constant(system.state_dim(), 0.01);
}

// Runs `steps` periods delivering x[t] to the controller with a fixed delay: the update
// generated at t is offered just before the control of t + delay. The last delay + 1 samples
// are kept in a preallocated ring, so the loop allocates nothing (fast under sanitizers).
void run_fixed_delay(ControlLoop& loop, Step steps, Step delay) {
  const auto slots = static_cast<std::size_t>(delay) + 1;
  std::vector<Vector> sent(slots, Vector::Zero(loop.sample().size()));
  for (Step t = 0; t < steps; ++t) {
    sent[static_cast<std::size_t>(t) % slots] = loop.sample();
    if (t >= delay) loop.offer_update(t - delay, sent[static_cast<std::size_t>(t - delay) % slots]);
    loop.control();
  }
}

TEST(ControlLoop, StartsFromTheKnownInitialState) {
  // The controller knows x[0] (ν(1) = 0): at t = 0 the estimate is x[0] with Δ = 0, and at
  // t = 1 without any update Δ[1] = 1 as in the paper's Fig. AoI.
  const Designed d = designed("pendulum");
  const Vector x0 = initial_state_for(d.system);
  ControlLoop loop(d.system, d.design, NoiseStream(kSeed, 0), x0);
  EXPECT_EQ(loop.step(), 0);
  EXPECT_EQ(loop.sample(), x0);
  EXPECT_FALSE(loop.offer_update(0, x0));  // not fresher than what the controller knows
  loop.control();
  EXPECT_EQ(loop.age(), 0);
  EXPECT_EQ(loop.estimate(), x0);
  EXPECT_LE((loop.input() + d.design.L * x0).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(loop.step(), 1);
  loop.control();
  EXPECT_EQ(loop.age(), 1);
}

TEST(ControlLoop, DelayOneUpdatesGiveAgeOneAndFiniteCost) {
  for (const std::string name : {"easy", "mid", "hard", "pendulum", "pendulum_physical"}) {
    const Designed d = designed(name);
    ControlLoop loop(d.system, d.design, NoiseStream(kSeed, 1),
                     initial_state_for(d.system));
    Vector previous_x, previous_u;
    for (Step t = 0; t < 3000; ++t) {
      const Vector x = loop.sample();
      loop.control();
      if (t >= 1) {
        ASSERT_EQ(loop.age(), 1) << name << " t=" << t;
        // With Δ = 1: x̂[t] = A x[t−1] + B u[t−1] (eq. estimator), u[t] = −L x̂[t].
        const Vector expected = d.system.A() * previous_x + d.system.B() * previous_u;
        ASSERT_LE((loop.estimate() - expected).cwiseAbs().maxCoeff(),
                  1e-12 * std::max(1.0, expected.cwiseAbs().maxCoeff()))
            << name << " t=" << t;
      }
      ASSERT_LE((loop.input() + d.design.L * loop.estimate()).cwiseAbs().maxCoeff(),
                1e-12 * std::max(1.0, loop.input().cwiseAbs().maxCoeff()))
          << name;
      EXPECT_EQ(loop.offer_update(t, x), t > 0) << name;
      previous_x = x;
      previous_u = loop.input();
    }
    const LoopMetrics& m = loop.metrics();
    EXPECT_EQ(m.samples(), 2000) << name;
    EXPECT_EQ(m.mean_aoi(), 1.0) << name;
    EXPECT_EQ(m.max_aoi(), 1) << name;
    // Δ ≡ 1 ⇒ MSE = MSE(1) = tr Σ and nMSE = 1 (eq. normalizedMSE), up to the rounding of
    // summing 2000 equal terms (≤ 2000 ε relative).
    EXPECT_NEAR(m.mean_mse(), d.system.sigma().trace(), 1e-12 * d.system.sigma().trace()) << name;
    EXPECT_NEAR(m.mean_nmse(), 1.0, 1e-12) << name;
    EXPECT_TRUE(std::isfinite(m.mean_lqg_cost())) << name;
    EXPECT_GT(m.mean_lqg_cost(), 0.0) << name;
    EXPECT_FALSE(loop.diverged()) << name;
    EXPECT_EQ(loop.error_model().noise_trace(), d.system.sigma().trace()) << name;
  }
}

TEST(ControlLoop, LqgCostWithDelayOneMatchesClosedForm) {
  // Scalar loop, Δ ≡ 1: x̂[t] = x[t] − w[t−1], so x[t+1] = c x[t] + BL w[t−1] + w[t] with
  // c = A − BL. The stationary moments are
  //   E x² = σ²(1 + A²/(1 − c²)),  E u² = L² σ² A²/(1 − c²)   (u = −L(x − w[t−1])),
  // and E F = Q E x² + R E u² (eq. lqg_cost). The window mean over 100000 periods is compared
  // within 5 standard errors, the SE estimated by batch means (200 batches of 500 periods;
  // the autocorrelation of the stage cost dies out within a few periods since |c| ≈ 0.01).
  const Designed d = designed("hard");
  const double A = 1.2, B = 1.0, Q = 100.0, R = 1.0, sigma2 = 1.0;
  const double L = d.design.L(0, 0);
  const double c = A - B * L;
  const double expected = Q * sigma2 * (1.0 + A * A / (1.0 - c * c)) +
                          R * L * L * sigma2 * A * A / (1.0 - c * c);
  constexpr Step kBatches = 200, kBatch = 500, kFirst = 100;
  const EvaluationWindow window{kFirst, kFirst + kBatches * kBatch - 1};
  ControlLoop loop(d.system, d.design, NoiseStream(kSeed, 2),
                   initial_state_for(d.system), window);
  std::vector<double> batch(kBatches, 0.0);
  double total = 0.0;
  Vector x(1);
  for (Step t = 0; t <= window.last; ++t) {
    x = loop.sample();
    loop.control();
    loop.offer_update(t, x);
    if (window.contains(t)) {
      const double cost = Q * x(0) * x(0) + R * loop.input()(0) * loop.input()(0);
      batch[static_cast<std::size_t>((t - kFirst) / kBatch)] += cost / kBatch;
      total += cost;
    }
  }
  const double n = static_cast<double>(window.length());
  // The loop's own KPI is the mean of the same stage costs (eq. simLQG).
  EXPECT_NEAR(loop.metrics().mean_lqg_cost(), total / n, 1e-12 * total / n);
  double mean = 0, var = 0;
  for (double b : batch) mean += b / kBatches;
  for (double b : batch) var += (b - mean) * (b - mean) / (kBatches - 1);
  const double se = std::sqrt(var / kBatches);
  EXPECT_NEAR(total / n, expected, 5.0 * se) << "se " << se;
  EXPECT_LT(se, 0.01 * expected);  // the check is sharp: 5 SE < 5 % of the value
}

// Var of the mean of s[t] = e[t]ᵀ W e[t] over n consecutive periods at fixed Δ. With
// e[t] = Σ_{d=1..Δ} A^{d−1} w[t−d] (eq. estimationerror), e[t] and e[t+k] are jointly
// Gaussian with cross-covariance C_k = Σ_{d=1..Δ−k} A^{d−1} Σ (A^{d+k−1})ᵀ (independent for
// k ≥ Δ), and Cov(s[t], s[t+k]) = 2 tr(W C_k W C_kᵀ) (Isserlis). Hence
//   Var(mean) ≈ (γ₀ + 2 Σ_{k=1..Δ−1} γ_k) / n,  γ_k = 2 tr(W C_k W C_kᵀ);
// W = I gives the squared estimation error, γ_k = 2 ‖C_k‖_F².
double variance_of_mean_quadratic_error(const Matrix& A, const Matrix& sigma, const Matrix& W,
                                        Step age, double n) {
  const auto dim = A.rows();
  std::vector<Matrix> powers = {Matrix::Identity(dim, dim)};
  for (Step k = 1; k < 2 * age; ++k) powers.push_back(A * powers.back());
  double long_run = 0;
  for (Step k = 0; k < age; ++k) {
    Matrix C = Matrix::Zero(dim, dim);
    for (Step d = 1; d <= age - k; ++d) {
      C += powers[static_cast<std::size_t>(d - 1)] * sigma *
           powers[static_cast<std::size_t>(d + k - 1)].transpose();
    }
    const double gamma = 2.0 * (W * C * W * C.transpose()).trace();
    long_run += k == 0 ? gamma : 2.0 * gamma;
  }
  return long_run / n;
}

TEST(ControlLoop, ModelMseMatchesEmpiricalSquaredError) {
  // At a fixed AoI Δ, E‖x[t] − x̂[t]‖² = MSE(Δ) (eq. MSEage). Each update is delivered with
  // delay Δ, so Δ[t] = Δ for every t in the window; the loop's mean squared estimation error
  // over 50000 periods must lie within 5 standard errors of MSE(Δ), the SE computed exactly
  // from A and Σ above. Δ = 1..8 for the paper's hard scalar loop and the printed pendulum.
  constexpr Step kPeriods = 50000, kFirst = 20;
  const EvaluationWindow window{kFirst, kFirst + kPeriods - 1};
  for (const std::string name : {"hard", "pendulum"}) {
    const Designed d = designed(name);
    for (Step age = 1; age <= 8; ++age) {
      ControlLoop loop(d.system, d.design,
                       NoiseStream(kSeed, static_cast<std::uint64_t>(age)),
                       initial_state_for(d.system), window);
      run_fixed_delay(loop, window.last + 1, age);
      const LoopMetrics& m = loop.metrics();
      ASSERT_EQ(m.samples(), kPeriods);
      ASSERT_EQ(m.mean_aoi(), static_cast<double>(age)) << name;
      ASSERT_EQ(m.max_aoi(), age) << name;
      const double mse = loop.error_model().mse(age);
      // Mean of 50000 equal terms: exact up to the summation's ≤ 50000 ε relative.
      EXPECT_NEAR(m.mean_mse(), mse, 1e-10 * mse) << name << " age " << age;
      const double se =
          std::sqrt(variance_of_mean_quadratic_error(d.system.A(), d.system.sigma(),
                                                     Matrix::Identity(d.system.state_dim(),
                                                                      d.system.state_dim()),
                                                     age, kPeriods));
      EXPECT_NEAR(m.mean_estimation_error_sq(), mse, 5.0 * se) << name << " age " << age;
      EXPECT_LT(5.0 * se, 0.1 * mse) << name << " age " << age;  // sharp enough to matter
      EXPECT_FALSE(loop.diverged()) << name;
    }
  }
}

TEST(ControlLoop, LqgCostExceedsFullInformationCostByTheControlCost) {
  // Certainty-equivalent LQG (docs/control.md). Completing the square with the DARE gives, on
  // every step and for any x, u,
  //   xᵀQx + uᵀRu = xᵀPx − (Ax + Bu)ᵀP(Ax + Bu) + (u + Lx)ᵀ(R + BᵀPB)(u + Lx),
  // and with u = −L x̂ the last term is eᵀMe, e = x − x̂, M = Lᵀ(BᵀPB + R)L. In steady state
  // E[(Ax + Bu)ᵀP(Ax + Bu)] = E[x⁺ᵀPx⁺] − tr(PΣ) = E[xᵀPx] − tr(PΣ), so the mean stage cost
  // is tr(PΣ) + E[eᵀMe], and at a fixed AoI Δ, E[eᵀMe] = tr(M Σ(Δ)) = control_cost(Δ). Each
  // update is delivered with delay Δ (Δ[t] = Δ on every step of the window). Three checks:
  //  1. the identity on every step, to rounding (1e-9 of the terms' size);
  //  2. the mean of eᵀMe within 5 standard errors of control_cost(Δ), the SE exact from A, Σ
  //     and M (variance_of_mean_quadratic_error), and 5 SE below a quarter of the increment
  //     C(Δ + 1) − C(Δ), so that an age off by one fails;
  //  3. the loop's mean LQG cost KPI within 5 SE of tr(PΣ) + C(Δ), the SE from batch means
  //     (100 batches, each far longer than the stage cost's correlation time: Δ periods plus
  //     the closed loop's, ρ(A − BL) ≈ 0.95 for the pendulum), so the tolerance shrinks as
  //     1/√(periods). For the hard loop 5 SE is also below a quarter of the increment; for the
  //     pendulum the stage cost's variance, of the order of tr(PΣ), keeps this check loose
  //     at an affordable length and checks 1 and 2 carry the comparison.
  constexpr Step kBatches = 100, kFirst = 200;
  for (const std::string name : {"hard", "pendulum"}) {
    const Designed d = designed(name);
    const Matrix& A = d.system.A();
    const Matrix& B = d.system.B();
    const Matrix& P = d.design.P;
    const Matrix& M = d.design.control_cost_weight;
    const Step batch_length = name == "hard" ? 500 : 2000;
    const EvaluationWindow window{kFirst, kFirst + kBatches * batch_length - 1};
    const auto periods = static_cast<double>(window.length());
    const double full_information = (P * d.system.sigma()).trace();
    // The pendulum's runs are 4x longer: three ages keep the test short under sanitizers.
    const std::vector<Step> ages = name == "hard" ? std::vector<Step>{1, 2, 3, 5, 8}
                                                  : std::vector<Step>{1, 3, 8};
    for (const Step age : ages) {
      SCOPED_TRACE(testing::Message() << name << " age " << age);
      ControlLoop loop(d.system, d.design,
                       NoiseStream(kSeed, 40 + static_cast<std::uint64_t>(age)),
                       initial_state_for(d.system), window);
      const auto slots = static_cast<std::size_t>(age) + 1;
      std::vector<Vector> sent(slots, Vector::Zero(d.system.state_dim()));
      std::vector<double> batch(static_cast<std::size_t>(kBatches), 0.0);
      double error_cost_sum = 0.0;
      for (Step t = 0; t <= window.last; ++t) {
        sent[static_cast<std::size_t>(t) % slots] = loop.sample();
        if (t >= age) loop.offer_update(t - age, sent[static_cast<std::size_t>(t - age) % slots]);
        const Vector x = loop.sample();
        loop.control();
        if (!window.contains(t)) continue;
        ASSERT_EQ(loop.age(), age);
        const Vector& u = loop.input();
        const double cost = lqg_stage_cost(d.system.Q(), d.system.R(), x, u);
        const Vector e = x - loop.estimate();
        const double error_cost = e.dot(M * e);
        const Vector next_mean = A * x + B * u;
        const double value_now = x.dot(P * x);
        const double value_next = next_mean.dot(P * next_mean);
        ASSERT_NEAR(cost, value_now - value_next + error_cost,
                    1e-9 * (value_now + value_next + error_cost + cost));
        error_cost_sum += error_cost;
        batch[static_cast<std::size_t>((t - kFirst) / batch_length)] +=
            cost / static_cast<double>(batch_length);
      }
      const ErrorModel& model = loop.error_model();
      const double C = model.control_cost(age);
      const double increment = model.control_cost(age + 1) - C;
      const double error_se = std::sqrt(
          variance_of_mean_quadratic_error(A, d.system.sigma(), M, age, periods));
      EXPECT_NEAR(error_cost_sum / periods, C, 5.0 * error_se) << "se " << error_se;
      EXPECT_LT(5.0 * error_se, 0.25 * increment);

      double mean = 0, var = 0;
      for (double b : batch) mean += b / static_cast<double>(kBatches);
      for (double b : batch) var += (b - mean) * (b - mean) / static_cast<double>(kBatches - 1);
      const double se = std::sqrt(var / static_cast<double>(kBatches));
      const double measured = loop.metrics().mean_lqg_cost();
      EXPECT_NEAR(measured, mean, 1e-9 * mean);  // the KPI is the mean of those costs
      EXPECT_NEAR(measured, full_information + C, 5.0 * se) << "se " << se << " C " << C;
      if (name == "hard") {
        EXPECT_LT(5.0 * se, 0.25 * increment);
      }
    }
  }
}

struct RunResult {
  std::vector<Vector> states;
  LoopMetrics metrics;
};

// A loop whose updates arrive with a random pattern drawn from the loop's own network
// stream: lost with probability 0.3, otherwise delivered 1..4 periods after generation.
class PatternedLoop {
 public:
  PatternedLoop(const Designed& d, std::uint64_t seed, std::uint64_t loop_id)
      : loop_(d.system, d.design, NoiseStream(seed, loop_id),
              initial_state_for(d.system), EvaluationWindow{100, 1500}),
        network_(seed, StreamPurpose::medium, loop_id) {}

  void step() {
    const Step t = loop_.step();
    result_.states.push_back(loop_.sample());
    for (auto it = in_flight_.begin(); it != in_flight_.end();) {
      if (it->deliver_at <= t) {
        loop_.offer_update(it->generated, it->state);
        it = in_flight_.erase(it);
      } else {
        ++it;
      }
    }
    loop_.control();
    if (!network_.bernoulli(0.3)) {
      in_flight_.push_back({t + 1 + static_cast<Step>(network_.below(4)), t,
                            result_.states.back()});
    }
  }

  RunResult result() const {
    RunResult r = result_;
    r.states.push_back(loop_.sample());
    r.metrics = loop_.metrics();
    return r;
  }

 private:
  struct Update {
    Step deliver_at;
    Step generated;
    Vector state;
  };
  ControlLoop loop_;
  RandomStream network_;
  std::vector<Update> in_flight_;
  RunResult result_;
};

constexpr Step kReproSteps = 1600;

RunResult run_alone(const Designed& d, std::uint64_t seed, std::uint64_t loop_id) {
  PatternedLoop loop(d, seed, loop_id);
  for (Step t = 0; t < kReproSteps; ++t) loop.step();
  return loop.result();
}

// Bit-identical: trajectories compared with ==, metrics with EXPECT_EQ on doubles.
void expect_identical(const RunResult& a, const RunResult& b, const std::string& what) {
  ASSERT_EQ(a.states.size(), b.states.size()) << what;
  for (std::size_t t = 0; t < a.states.size(); ++t) {
    ASSERT_TRUE(a.states[t] == b.states[t]) << what << " differs at t=" << t;
  }
  EXPECT_EQ(a.metrics.samples(), b.metrics.samples()) << what;
  EXPECT_EQ(a.metrics.mean_aoi(), b.metrics.mean_aoi()) << what;
  EXPECT_EQ(a.metrics.max_aoi(), b.metrics.max_aoi()) << what;
  EXPECT_EQ(a.metrics.mean_mse(), b.metrics.mean_mse()) << what;
  EXPECT_EQ(a.metrics.mean_nmse(), b.metrics.mean_nmse()) << what;
  EXPECT_EQ(a.metrics.mean_estimation_error_sq(), b.metrics.mean_estimation_error_sq()) << what;
  EXPECT_EQ(a.metrics.mean_lqg_cost(), b.metrics.mean_lqg_cost()) << what;
}

TEST(ControlLoop, SameSeedGivesBitIdenticalRuns) {
  const Designed d = designed("pendulum");
  const RunResult first = run_alone(d, kSeed, 3);
  const RunResult second = run_alone(d, kSeed, 3);
  expect_identical(first, second, "same seed");
  // The pattern really varies the AoI, so the comparison covers replays and idle steps.
  EXPECT_GT(first.metrics.max_aoi(), 2);
}

TEST(ControlLoop, DifferentSeedOrLoopGivesDifferentRuns) {
  const Designed d = designed("pendulum");
  const RunResult base = run_alone(d, kSeed, 3);
  for (const auto& [seed, id] : {std::pair<std::uint64_t, std::uint64_t>{kSeed + 1, 3},
                                 std::pair<std::uint64_t, std::uint64_t>{kSeed, 4}}) {
    const RunResult other = run_alone(d, seed, id);
    // x[0] is shared; from x[1] on the noise differs, so no later state may coincide.
    int equal = 0;
    for (std::size_t t = 1; t < base.states.size(); ++t) {
      equal += base.states[t] == other.states[t] ? 1 : 0;
    }
    EXPECT_EQ(equal, 0) << seed << "/" << id;
    EXPECT_NE(base.metrics.mean_lqg_cost(), other.metrics.mean_lqg_cost()) << seed << "/" << id;
    EXPECT_NE(base.metrics.mean_estimation_error_sq(), other.metrics.mean_estimation_error_sq());
  }
}

TEST(ControlLoop, LoopOrderAndInterleavingDoNotMatter) {
  // Streams are per loop, so running three loops one after another, in reverse, or
  // interleaved step by step gives the same per-loop results.
  const Designed pendulum = designed("pendulum");
  const Designed hard = designed("hard");
  const Designed* classes[3] = {&pendulum, &hard, &pendulum};
  std::vector<RunResult> alone;
  for (std::uint64_t id = 0; id < 3; ++id) alone.push_back(run_alone(*classes[id], kSeed, id));
  std::vector<RunResult> reversed(3);
  for (std::uint64_t id = 3; id-- > 0;) reversed[id] = run_alone(*classes[id], kSeed, id);
  std::vector<PatternedLoop> interleaved;
  for (std::uint64_t id = 0; id < 3; ++id) interleaved.emplace_back(*classes[id], kSeed, id);
  for (Step t = 0; t < kReproSteps; ++t) {
    // Vary the order within each period too.
    for (std::size_t k = 0; k < 3; ++k) interleaved[(k + static_cast<std::size_t>(t)) % 3].step();
  }
  for (std::size_t id = 0; id < 3; ++id) {
    expect_identical(alone[id], reversed[id], "reversed, loop " + std::to_string(id));
    expect_identical(alone[id], interleaved[id].result(), "interleaved, loop " + std::to_string(id));
  }
}

TEST(ControlLoop, DivergesWithoutUpdatesOnlyForUnstablePlant) {
  // Hard loop (A = 1.2) and no update ever: the controller's prediction decays under
  // A − BL while the true state's error grows like 1.2^t, so Q x² overflows once
  // 1.2^{2t} ≳ 1e306, near t ≈ 1930. At t = 1000 the cost (≈ 1e160) is still finite.
  const Designed hard = designed("hard");
  ControlLoop loop(hard.system, hard.design, NoiseStream(kSeed, 5),
                   initial_state_for(hard.system));
  for (Step t = 0; t < 1000; ++t) loop.control();
  EXPECT_FALSE(loop.diverged());
  EXPECT_EQ(loop.age(), 999);
  for (Step t = 1000; t < 2500; ++t) loop.control();
  EXPECT_TRUE(loop.diverged());
  // The easy loop (A = 1) without updates drifts like a random walk but stays finite.
  const Designed easy = designed("easy");
  ControlLoop drift(easy.system, easy.design, NoiseStream(kSeed, 6),
                    initial_state_for(easy.system));
  for (Step t = 0; t < 2500; ++t) drift.control();
  EXPECT_FALSE(drift.diverged());
}

}  // namespace
}  // namespace ncsmac
