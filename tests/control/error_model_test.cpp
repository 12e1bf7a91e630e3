// Tests for src/control/error_model.cpp: the MSE as a function of AoI,
//   MSE(Δ) = Σ_{d=1..Δ} tr((Aᵀ)^{d−1} A^{d−1} Σ)   (paper eq. MSEage), MSE(0) = 0,
//   nMSE(Δ) = MSE(Δ) / tr(Σ)                       (paper eq. normalizedMSE),
// against scipy/numpy (tests/fixtures/control/mse.toml), the scalar closed form
// σ²(a^{2Δ} − 1)/(a² − 1), and the overflow-free logarithms for unstable A; and the control
// cost C(Δ) = tr(M Σ(Δ)) against tests/fixtures/control/control_cost.toml and closed forms.
#include "ncsmac/control/error_model.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <stdexcept>
#include <string>

#include "fixture_support.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

using testing::fixture_matrix;
using testing::fixture_path;

constexpr double kInf = std::numeric_limits<double>::infinity();

Matrix scalar(double v) { return Matrix::Constant(1, 1, v); }

// σ² Σ_{d=1..Δ} a^{2(d−1)} in closed form.
double scalar_mse(double a, double sigma2, Step age) {
  const double a2 = a * a;
  if (a2 == 1.0) return sigma2 * static_cast<double>(age);
  return sigma2 * (std::pow(a2, static_cast<double>(age)) - 1.0) / (a2 - 1.0);
}

// ln of the same for |a| > 1 without overflow: 2Δ ln|a| + ln σ² + ln(1 − a^{−2Δ}) − ln(a² − 1).
double scalar_log_mse(double a, double sigma2, Step age) {
  const double a2 = a * a;
  const double d = static_cast<double>(age);
  return d * std::log(a2) + std::log(sigma2) + std::log1p(-std::pow(a2, -d)) - std::log(a2 - 1.0);
}

TEST(ErrorModel, MatchesFixtureOnEveryCase) {
  // The fixture sums numpy matrix powers with math.fsum; the model multiplies A Σ Aᵀ
  // recursively. Every term is the trace of a PSD matrix (no cancellation), so the two agree
  // to ~Δ·ε per term: observed < 1e-15, 1e-12 required.
  const toml::table fixture = toml::parse_file(fixture_path("control/mse.toml"));
  const toml::array& cases = *fixture["case"].as_array();
  ASSERT_EQ(cases.size(), 6U);
  for (const toml::node& node : cases) {
    const toml::table& c = *node.as_table();
    const std::string name = c["name"].value<std::string>().value();
    const Matrix sigma = fixture_matrix(c["sigma"]);
    const ErrorModel model(fixture_matrix(c["A"]), sigma);
    const toml::array& mse = *c["mse"].as_array();
    const toml::array& nmse = *c["nmse"].as_array();
    ASSERT_EQ(mse.size(), 30U) << name;
    EXPECT_EQ(model.mse(0), 0.0) << name;
    EXPECT_EQ(model.nmse(0), 0.0) << name;
    EXPECT_NEAR(model.noise_trace(), sigma.trace(), 1e-15 * sigma.trace()) << name;
    for (std::size_t i = 0; i < mse.size(); ++i) {
      const Step age = static_cast<Step>(i) + 1;
      const double ref = mse.get(i)->value<double>().value();
      const double nref = nmse.get(i)->value<double>().value();
      EXPECT_NEAR(model.mse(age), ref, 1e-12 * ref) << name << " age " << age;
      EXPECT_NEAR(model.nmse(age), nref, 1e-12 * nref) << name << " age " << age;
      EXPECT_NEAR(model.log_mse(age), std::log(ref), 1e-12 * std::max(1.0, std::abs(std::log(ref))))
          << name << " age " << age;
    }
    // nMSE(1) = 1 by construction (paper: MSE_{Δ=1} = tr Σ).
    EXPECT_NEAR(model.nmse(1), 1.0, 1e-15) << name;
  }
}

TEST(ErrorModel, ScalarClosedForm) {
  // 200 terms summed sequentially: relative rounding ≲ 200·ε; pow() adds a few ulps → 1e-12.
  for (const double a : {0.5, 1.0, 1.1, 1.2, -1.3}) {
    for (const double sigma2 : {1.0, 0.04}) {
      const ErrorModel model(scalar(a), scalar(sigma2));
      EXPECT_EQ(model.mse(0), 0.0);
      for (Step age = 1; age <= 200; ++age) {
        const double expected = scalar_mse(a, sigma2, age);
        ASSERT_NEAR(model.mse(age), expected, 1e-12 * expected) << a << " " << age;
        ASSERT_NEAR(model.nmse(age), expected / sigma2, 1e-12 * expected / sigma2) << a;
        ASSERT_NEAR(model.log_nmse(age), std::log(expected / sigma2),
                    1e-12 * std::max(1.0, std::log(expected / sigma2)))
            << a << " " << age;
      }
    }
  }
}

TEST(ErrorModel, ZeroAgeAndNegativeAge) {
  const ErrorModel model(scalar(1.2), scalar(1.0));
  EXPECT_EQ(model.mse(0), 0.0);
  EXPECT_EQ(model.nmse(0), 0.0);
  EXPECT_EQ(model.log_mse(0), -kInf);
  EXPECT_EQ(model.log_nmse(0), -kInf);
  EXPECT_THROW(model.mse(-1), std::out_of_range);
  EXPECT_THROW(model.nmse(-1), std::out_of_range);
  EXPECT_THROW(model.log_mse(-1), std::out_of_range);
  EXPECT_THROW(model.log_nmse(-1), std::out_of_range);
}

TEST(ErrorModel, LookupOrderDoesNotMatter) {
  // The tables grow on demand; a large first lookup must not change smaller ones.
  const Matrix A = (Matrix(2, 2) << 1.05, 0.3, -0.2, 0.8).finished();
  const Matrix sigma = (Matrix(2, 2) << 1.0, 0.2, 0.2, 0.5).finished();
  const ErrorModel forward(A, sigma);
  const ErrorModel backward(A, sigma);
  backward.mse(60);
  // The two tables grow separately: one grown far ahead of the other changes neither.
  const ErrorModel logs_first(A, sigma);
  logs_first.log_mse(90);
  const ErrorModel scalar_plain_first(scalar(1.2), scalar(1.0));
  const ErrorModel scalar_logs_first(scalar(1.2), scalar(1.0));
  scalar_plain_first.mse(2500);  // past the plain sum's overflow
  scalar_logs_first.log_mse(2500);
  for (Step age = 0; age <= 60; ++age) {
    EXPECT_EQ(forward.mse(age), backward.mse(age)) << age;
    EXPECT_EQ(forward.log_mse(age), backward.log_mse(age)) << age;
    EXPECT_EQ(forward.mse(age), logs_first.mse(age)) << age;
    EXPECT_EQ(forward.log_mse(age), logs_first.log_mse(age)) << age;
  }
  for (Step age = 0; age <= 2500; ++age) {
    ASSERT_EQ(scalar_plain_first.mse(age), scalar_logs_first.mse(age)) << age;
    ASSERT_EQ(scalar_plain_first.log_mse(age), scalar_logs_first.log_mse(age)) << age;
  }
}

TEST(ErrorModel, UnstableLoopOverflowsButLogStaysFiniteAndOrdered) {
  // A = 1.2: a^{2Δ} exceeds the double range near Δ ≈ 1945 (1.44^Δ / 0.44 > 1.8e308).
  const ErrorModel hard(scalar(1.2), scalar(1.0));
  const ErrorModel mid(scalar(1.1), scalar(1.0));
  // Below the overflow the plain value is still right: ~1900 recursive products accumulate
  // ≲ 4000 ε of relative error, so 1e-11.
  EXPECT_NEAR(hard.mse(1900), scalar_mse(1.2, 1.0, 1900), 1e-11 * scalar_mse(1.2, 1.0, 1900));
  EXPECT_TRUE(std::isfinite(hard.mse(1900)));
  EXPECT_EQ(hard.mse(5000), kInf);
  EXPECT_EQ(hard.nmse(5000), kInf);
  EXPECT_EQ(mid.mse(5000), kInf);  // 1.21^5000 overflows too
  // The logarithms follow the closed form; log_scale accumulates one rounded addition per
  // step (≈ 5000 · ulp(1823) ≈ 1e-9 absolute at worst), so 1e-11 relative.
  for (const Step age : {Step{1}, Step{10}, Step{1900}, Step{1950}, Step{3000}, Step{5000}}) {
    EXPECT_NEAR(hard.log_mse(age), scalar_log_mse(1.2, 1.0, age),
                1e-11 * std::max(1.0, std::abs(scalar_log_mse(1.2, 1.0, age))))
        << age;
    EXPECT_NEAR(mid.log_mse(age), scalar_log_mse(1.1, 1.0, age),
                1e-11 * std::max(1.0, std::abs(scalar_log_mse(1.1, 1.0, age))))
        << age;
  }
  EXPECT_TRUE(std::isfinite(hard.log_mse(5000)));
  EXPECT_EQ(hard.log_nmse(5000), hard.log_mse(5000));  // tr Σ = 1
  // Strictly increasing in Δ (paper: MSE is strictly increasing), across the overflow.
  for (Step age = 1; age <= 5000; ++age) {
    ASSERT_GT(hard.log_mse(age), hard.log_mse(age - 1)) << age;
    ASSERT_GT(mid.log_mse(age), mid.log_mse(age - 1)) << age;
  }
  // A ranking by log_mse keeps the right order where mse() says inf = inf.
  EXPECT_LT(mid.log_mse(5000), hard.log_mse(5000));
  EXPECT_LT(mid.log_nmse(5000), hard.log_nmse(5000));
}

TEST(ErrorModel, MatrixLogMseMatchesPlainValues) {
  // For a matrix A the scaled recursion must agree with ln of the plain sum while finite,
  // and keep growing like 2Δ ln ρ(A) after the plain sum overflows.
  const Matrix A = (Matrix(2, 2) << 1.3, 0.5, 0.0, 0.7).finished();
  const Matrix sigma = (Matrix(2, 2) << 0.5, 0.1, 0.1, 0.3).finished();
  const ErrorModel model(A, sigma);
  for (Step age = 1; age <= 1000; ++age) {
    const double plain = model.mse(age);
    if (!std::isfinite(plain)) break;
    ASSERT_NEAR(model.log_mse(age), std::log(plain), 1e-11 * std::max(1.0, std::log(plain)))
        << age;
  }
  EXPECT_EQ(model.mse(4000), kInf);
  // Asymptotically MSE(Δ+1)/MSE(Δ) → ρ(A)² = 1.69.
  EXPECT_NEAR(model.log_mse(4001) - model.log_mse(4000), std::log(1.69), 1e-9);
}

TEST(ErrorModel, NoiselessAndNilpotentLoops) {
  // Σ = 0: the controller never loses track; nMSE is defined as 0, logs as −∞.
  const ErrorModel noiseless(scalar(1.2), scalar(0.0));
  EXPECT_EQ(noiseless.mse(10), 0.0);
  EXPECT_EQ(noiseless.nmse(10), 0.0);
  EXPECT_EQ(noiseless.log_mse(10), -kInf);
  EXPECT_EQ(noiseless.log_nmse(10), -kInf);
  // A = 0: only the d = 1 term survives, MSE(Δ) = tr Σ for Δ ≥ 1.
  const Matrix sigma = (Matrix(2, 2) << 2.0, 0.5, 0.5, 1.0).finished();
  const ErrorModel deadbeat(Matrix::Zero(2, 2), sigma);
  for (Step age = 1; age <= 5; ++age) {
    EXPECT_EQ(deadbeat.mse(age), 3.0) << age;
    EXPECT_NEAR(deadbeat.log_mse(age), std::log(3.0), 1e-15) << age;
  }
}

std::string rejected_field(const Matrix& A, const Matrix& sigma) {
  try {
    ErrorModel model(A, sigma);
  } catch (const ModelError& e) {
    return e.field();
  }
  return "";
}

TEST(ErrorModel, RejectsBadDimensionsAndTrace) {
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 3), Matrix::Identity(2, 2)), "A");
  EXPECT_EQ(rejected_field(Matrix(0, 0), Matrix(0, 0)), "A");
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 2), Matrix::Identity(3, 3)), "sigma");
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 2), -Matrix::Identity(2, 2)), "sigma");
  Matrix nan_sigma = Matrix::Identity(2, 2);
  nan_sigma(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 2), nan_sigma), "sigma");
}

TEST(ErrorModel, RejectsCovarianceThatIsNotSymmetricPositiveSemiDefinite) {
  // error_model.hpp: "Σ symmetric positive semi-definite of the same size (ModelError
  // otherwise)". An indefinite Σ with a positive trace gives meaningless "MSE" values (here
  // MSE(1) = 0.5 from variances 1 and −0.5), and a non-symmetric one is not a covariance.
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 2), Vector{{1.0, -0.5}}.asDiagonal()), "sigma");
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 2),
                           (Matrix(2, 2) << 1.0, 0.9, -0.9, 1.0).finished()),
            "sigma");
}

TEST(ErrorModel, ControlCostMatchesFixtureOnEveryCase) {
  // M from our DARE and gain (design_lqr) against scipy's, then C(Δ) = tr(M Σ(Δ)) against
  // numpy's matrix powers. M inherits the DARE's 1e-9 agreement (riccati_test); C(Δ) adds only
  // sums of traces of PSD products (no cancellation), so 1e-9 relative for both.
  const toml::table fixture = toml::parse_file(fixture_path("control/control_cost.toml"));
  const toml::array& cases = *fixture["case"].as_array();
  ASSERT_EQ(cases.size(), 3U);
  for (const toml::node& node : cases) {
    const toml::table& c = *node.as_table();
    const std::string name = c["name"].value<std::string>().value();
    const Matrix A = fixture_matrix(c["A"]);
    const Matrix sigma = fixture_matrix(c["sigma"]);
    const LqrDesign design = design_lqr(
        LtiSystem(A, fixture_matrix(c["B"]), sigma, fixture_matrix(c["Q"]), fixture_matrix(c["R"])));
    const Matrix M_ref = fixture_matrix(c["M"]);
    EXPECT_LT(testing::relative_difference(design.control_cost_weight, M_ref), 1e-9) << name;
    const ErrorModel model(A, sigma, design.control_cost_weight);
    ASSERT_TRUE(model.has_control_cost());
    EXPECT_EQ(model.control_cost(0), 0.0) << name;
    EXPECT_EQ(model.log_control_cost(0), -kInf) << name;
    const toml::array& cost = *c["control_cost"].as_array();
    ASSERT_EQ(cost.size(), 30U) << name;
    for (std::size_t i = 0; i < cost.size(); ++i) {
      const Step age = static_cast<Step>(i) + 1;
      const double ref = cost.get(i)->value<double>().value();
      EXPECT_NEAR(model.control_cost(age), ref, 1e-9 * ref) << name << " age " << age;
      EXPECT_NEAR(model.log_control_cost(age), std::log(ref), 1e-9) << name << " age " << age;
    }
    // The MSE tables are those of the model without M, bit for bit.
    const ErrorModel plain(A, sigma);
    for (Step age = 0; age <= 30; ++age) {
      EXPECT_EQ(model.mse(age), plain.mse(age)) << name;
      EXPECT_EQ(model.log_mse(age), plain.log_mse(age)) << name;
    }
  }
}

TEST(ErrorModel, ControlCostClosedFormsAndOverflow) {
  // Scalar: C(Δ) = m·MSE(Δ) = m σ²(a^{2Δ} − 1)/(a² − 1). With M = I the control cost is the
  // MSE (tr Σ(Δ)), up to the summation order of tr(W C) (a few ulps: 1e-14 relative).
  for (const double a : {0.5, 1.0, 1.2}) {
    const ErrorModel model(scalar(a), scalar(0.5), scalar(3.0));
    for (Step age = 1; age <= 200; ++age) {
      const double expected = 3.0 * scalar_mse(a, 0.5, age);
      ASSERT_NEAR(model.control_cost(age), expected, 1e-12 * expected) << a << " " << age;
    }
  }
  const Matrix A = (Matrix(2, 2) << 1.05, 0.3, -0.2, 0.8).finished();
  const Matrix sigma = (Matrix(2, 2) << 1.0, 0.2, 0.2, 0.5).finished();
  const ErrorModel identity(A, sigma, Matrix::Identity(2, 2));
  for (Step age = 1; age <= 60; ++age) {
    ASSERT_NEAR(identity.control_cost(age), identity.mse(age), 1e-14 * identity.mse(age)) << age;
  }
  // Past the overflow of the plain sum the logarithm stays finite and follows the closed
  // form ln m + ln MSE(Δ) (1e-11 relative, as for log_mse).
  const ErrorModel hard(scalar(1.2), scalar(1.0), scalar(144.6));
  EXPECT_EQ(hard.control_cost(5000), kInf);
  for (const Step age : {Step{10}, Step{1900}, Step{5000}}) {
    const double expected = std::log(144.6) + scalar_log_mse(1.2, 1.0, age);
    EXPECT_NEAR(hard.log_control_cost(age), expected, 1e-11 * std::abs(expected)) << age;
  }
  // An error that costs nothing (M = 0, e.g. a stable loop with Q = 0 and so L = 0).
  const ErrorModel free(scalar(0.5), scalar(1.0), scalar(0.0));
  EXPECT_EQ(free.control_cost(7), 0.0);
  EXPECT_EQ(free.log_control_cost(7), -kInf);
  EXPECT_THROW(hard.control_cost(-1), std::out_of_range);
  EXPECT_THROW(hard.log_control_cost(-1), std::out_of_range);
}

TEST(ErrorModel, ControlCostNeedsAValidWeight) {
  const ErrorModel without(scalar(1.2), scalar(1.0));
  EXPECT_FALSE(without.has_control_cost());
  EXPECT_THROW(without.control_cost(1), std::logic_error);
  EXPECT_THROW(without.log_control_cost(1), std::logic_error);
  EXPECT_THROW(without.control_cost_weight(), std::logic_error);
  const auto rejected = [](const Matrix& weight) -> std::string {
    try {
      ErrorModel model(Matrix::Identity(2, 2), Matrix::Identity(2, 2), weight);
    } catch (const ModelError& e) {
      return e.field();
    }
    return "";
  };
  EXPECT_EQ(rejected(Matrix::Identity(2, 2)), "");
  EXPECT_EQ(rejected(Matrix::Identity(3, 3)), "control_cost_weight");
  EXPECT_EQ(rejected(Matrix(0, 0)), "control_cost_weight");
  EXPECT_EQ(rejected(-Matrix::Identity(2, 2)), "control_cost_weight");
  EXPECT_EQ(rejected((Matrix(2, 2) << 1.0, 0.5, 0.0, 1.0).finished()), "control_cost_weight");
}

}  // namespace
}  // namespace ncsmac
