// Tests for src/control/zero_order_hold.cpp: A_d = e^{A_c T}, B_d = ∫₀ᵀ e^{A_c s} ds B_c,
// against scipy (tests/fixtures/control/zoh.toml) and closed forms.
#include "ncsmac/control/zero_order_hold.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <string>

#include "fixture_support.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

using testing::fixture_matrix;
using testing::fixture_path;
using testing::relative_difference;

// Both sides evaluate the matrix exponential by scaling and squaring with a Padé
// approximant (scipy's expm, Eigen's MatrixFunctions), each accurate to a few ulps times the
// exponential's condition number, which is O(1) for these ‖A_c T‖ ≤ 3 (the fixture script also
// cross-checked cont2discrete against expm to 1e-12). 1e-12 leaves a wide margin over the
// observed ~1e-15 and still catches any formula error (wrong T, missing B scaling, ...).
constexpr double kFixtureTolerance = 1e-12;

TEST(ZeroOrderHold, MatchesScipyOnEveryFixtureCase) {
  const toml::table fixture = toml::parse_file(fixture_path("control/zoh.toml"));
  const toml::array& cases = *fixture["case"].as_array();
  ASSERT_GE(cases.size(), 9U);
  for (const toml::node& node : cases) {
    const toml::table& c = *node.as_table();
    const std::string name = c["name"].value<std::string>().value();
    const double T = c["sample_period_s"].value<double>().value();
    const DiscreteModel d = zero_order_hold(fixture_matrix(c["Ac"]), fixture_matrix(c["Bc"]), T);
    const Matrix Ad = fixture_matrix(c["Ad"]);
    const Matrix Bd = fixture_matrix(c["Bd"]);
    ASSERT_EQ(d.A.rows(), Ad.rows()) << name;
    ASSERT_EQ(d.A.cols(), Ad.cols()) << name;
    ASSERT_EQ(d.B.rows(), Bd.rows()) << name;
    ASSERT_EQ(d.B.cols(), Bd.cols()) << name;
    EXPECT_LT(relative_difference(d.A, Ad), kFixtureTolerance) << name;
    EXPECT_LT(relative_difference(d.B, Bd), kFixtureTolerance) << name;
  }
}

TEST(ZeroOrderHold, ScalarClosedForm) {
  // ẋ = a x + b u: A_d = e^{aT}, B_d = (e^{aT} − 1) b / a (expm1 avoids cancellation).
  struct Case {
    double a, b, T;
  };
  for (const Case c : {Case{-2.0, 3.0, 0.05}, Case{0.7, -1.5, 0.2}, Case{-0.01, 1.0, 2.0},
                       Case{3.0, 0.5, 1.0}}) {
    const DiscreteModel d =
        zero_order_hold(Matrix::Constant(1, 1, c.a), Matrix::Constant(1, 1, c.b), c.T);
    const double Ad = std::exp(c.a * c.T);
    const double Bd = std::expm1(c.a * c.T) * c.b / c.a;
    EXPECT_NEAR(d.A(0, 0), Ad, 1e-14 * std::abs(Ad)) << c.a;
    EXPECT_NEAR(d.B(0, 0), Bd, 1e-14 * std::abs(Bd)) << c.a;
  }
  // a = 0 (pure integrator): A_d = 1, B_d = b T.
  const DiscreteModel d = zero_order_hold(Matrix::Zero(1, 1), Matrix::Constant(1, 1, 2.0), 0.3);
  EXPECT_NEAR(d.A(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(d.B(0, 0), 0.6, 1e-15);
}

TEST(ZeroOrderHold, DoubleIntegratorClosedForm) {
  // ẍ = u: A_d = [1 T; 0 1], B_d = [T²/2; T] (A_c nilpotent, so the series ends).
  Matrix Ac(2, 2);
  Ac << 0, 1, 0, 0;
  const Matrix Bc = (Matrix(2, 1) << 0, 1).finished();
  for (double T : {0.001, 0.01, 0.1, 1.0, 5.0}) {
    const DiscreteModel d = zero_order_hold(Ac, Bc, T);
    const Matrix Ad = (Matrix(2, 2) << 1, T, 0, 1).finished();
    const Matrix Bd = (Matrix(2, 1) << T * T / 2, T).finished();
    EXPECT_LT(relative_difference(d.A, Ad), 1e-14) << T;
    EXPECT_LT(relative_difference(d.B, Bd), 1e-14) << T;
  }
}

TEST(ZeroOrderHold, TwoPeriodsComposeIntoOne) {
  // Semigroup property: holding u for 2T equals two steps of T with the same u:
  // A_d(2T) = A_d(T)², B_d(2T) = A_d(T) B_d(T) + B_d(T). Independent of any reference.
  Matrix Ac(3, 3);
  Ac << -0.5, 1.2, 0.0,  //
      -0.8, 0.1, 0.4,    //
      0.3, 0.0, -1.1;
  Matrix Bc(3, 2);
  Bc << 1.0, 0.0,  //
      0.5, -1.0,   //
      0.0, 2.0;
  const DiscreteModel one = zero_order_hold(Ac, Bc, 0.25);
  const DiscreteModel two = zero_order_hold(Ac, Bc, 0.5);
  EXPECT_LT(relative_difference(two.A, one.A * one.A), 1e-13);
  EXPECT_LT(relative_difference(two.B, one.A * one.B + one.B), 1e-13);
}

std::string rejected_field(const Matrix& Ac, const Matrix& Bc, double T) {
  try {
    zero_order_hold(Ac, Bc, T);
  } catch (const ModelError& e) {
    return e.field();
  }
  return "";
}

TEST(ZeroOrderHold, RejectsBadInput) {
  const Matrix A = Matrix::Identity(2, 2);
  const Matrix B = Matrix::Ones(2, 1);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rejected_field(A, B, 0.1), "");
  EXPECT_EQ(rejected_field(Matrix::Ones(2, 3), B, 0.1), "A_continuous");
  EXPECT_EQ(rejected_field(Matrix(0, 0), Matrix(0, 1), 0.1), "A_continuous");
  EXPECT_EQ(rejected_field(A, Matrix::Ones(3, 1), 0.1), "B_continuous");
  EXPECT_EQ(rejected_field(A, Matrix(2, 0), 0.1), "B_continuous");
  EXPECT_EQ(rejected_field(A, B, 0.0), "sample_period_s");
  EXPECT_EQ(rejected_field(A, B, -0.01), "sample_period_s");
  EXPECT_EQ(rejected_field(A, B, kNan), "sample_period_s");
  EXPECT_EQ(rejected_field(A, B, kInf), "sample_period_s");
  Matrix bad_A = A;
  bad_A(0, 1) = kNan;
  EXPECT_EQ(rejected_field(bad_A, B, 0.1), "A_continuous");
  Matrix bad_B = B;
  bad_B(1, 0) = -kInf;
  EXPECT_EQ(rejected_field(A, bad_B, 0.1), "B_continuous");
}

}  // namespace
}  // namespace ncsmac
