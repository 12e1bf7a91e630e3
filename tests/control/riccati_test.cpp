// Tests for src/control/riccati.cpp: the stabilising solution of paper eq. riccati,
//   P = Q + Aᵀ(P − PB(R + BᵀPB)⁻¹BᵀP)A,
// against the scalar closed form, scipy (tests/fixtures/control/dare.toml), and the
// documented ModelError preconditions.
#include "ncsmac/control/riccati.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <string>

#include "fixture_support.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

using testing::fixture_matrix;
using testing::fixture_path;
using testing::relative_difference;

Matrix scalar(double v) { return Matrix::Constant(1, 1, v); }

// The positive root of the scalar DARE, B²P² + bP − QR = 0 with b = R − QB² − A²R, i.e.
// P = (−b + √(b² + 4B²QR)) / (2B²); for b > 0 the equivalent 2QR / (b + √(b² + 4B²QR)) avoids
// cancellation. It is the stabilising root: A − BL = AR/(R + B²P) has modulus < 1 iff P is it.
double scalar_dare(double A, double B, double Q, double R) {
  const double b = R - Q * B * B - A * A * R;
  const double root = std::sqrt(b * b + 4.0 * B * B * Q * R);
  return b <= 0.0 ? (-b + root) / (2.0 * B * B) : 2.0 * Q * R / (b + root);
}

std::string rejected_field(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  try {
    solve_discrete_riccati(A, B, Q, R);
  } catch (const ModelError& e) {
    return e.field();
  }
  return "";
}

TEST(Riccati, ScalarClosedForm) {
  // The paper's three classes (Q = 100, R = 1, B = 1) and other scalars: negative A and B,
  // a strongly unstable A, a tiny Q on an unstable mode, and a stable A with Q = 0 (P = 0).
  // SDA stops when a doubling step changes P by < 1e-13 relative and converges
  // quadratically, so the result is exact to a few ulps of cond(P) ≈ O(1): 1e-11.
  struct Case {
    double A, B, Q, R;
  };
  for (const Case c : {Case{1.0, 1.0, 100.0, 1.0}, Case{1.1, 1.0, 100.0, 1.0},
                       Case{1.2, 1.0, 100.0, 1.0}, Case{-0.7, 2.0, 3.0, 0.5},
                       Case{2.5, -0.3, 1.0, 10.0}, Case{10.0, 1.0, 1.0, 1.0},
                       Case{1.5, 1.0, 1e-6, 1.0}, Case{0.9, 0.2, 5.0, 2.0},
                       Case{0.5, 1.0, 0.0, 1.0}}) {
    const RiccatiSolution s =
        solve_discrete_riccati(scalar(c.A), scalar(c.B), scalar(c.Q), scalar(c.R));
    const double P = scalar_dare(c.A, c.B, c.Q, c.R);
    EXPECT_NEAR(s.P(0, 0), P, 1e-11 * std::max(1.0, P)) << "A=" << c.A << " Q=" << c.Q;
    EXPECT_LT(s.relative_residual, 1e-8) << c.A;
    EXPECT_GE(s.iterations, 1) << c.A;
  }
}

TEST(Riccati, PaperScalarClassesAgreeWithFixture) {
  // The fixture's scalar values were checked against the same closed form by the script;
  // here the closed form above is checked against them, so the two references agree.
  EXPECT_NEAR(scalar_dare(1.0, 1.0, 100.0, 1.0), 100.99019513592785, 1e-12);
  EXPECT_NEAR(scalar_dare(1.1, 1.0, 100.0, 1.0), 101.19816025653532, 1e-12);
  EXPECT_NEAR(scalar_dare(1.2, 1.0, 100.0, 1.0), 101.42594106156042, 1e-12);
}

TEST(Riccati, MatchesScipyOnEveryFixtureCase) {
  // Tolerance 1e-9 relative (max entry, normalised by max(1, ‖P‖_max)): scipy's generalised
  // Schur solver and SDA are both backward stable, so they agree to about cond(DARE)·ε; the
  // worst case here (the pendulum, ‖P‖ ≈ 3e5 with entries spanning 4 decades) is conditioned
  // well below 1e6, giving < 1e-10. A wrong P (e.g. a non-stabilising root) is off by O(1).
  const toml::table fixture = toml::parse_file(fixture_path("control/dare.toml"));
  const toml::array& cases = *fixture["case"].as_array();
  ASSERT_EQ(cases.size(), 17U);
  for (const toml::node& node : cases) {
    const toml::table& c = *node.as_table();
    const std::string name = c["name"].value<std::string>().value();
    const Matrix A = fixture_matrix(c["A"]);
    const Matrix B = fixture_matrix(c["B"]);
    const Matrix Q = fixture_matrix(c["Q"]);
    const Matrix R = fixture_matrix(c["R"]);
    const Matrix P_ref = fixture_matrix(c["P"]);
    const RiccatiSolution s = solve_discrete_riccati(A, B, Q, R);
    EXPECT_LT(relative_difference(s.P, P_ref), 1e-9) << name;
    EXPECT_LT(s.relative_residual, 1e-8) << name;
    // The reported residual is the documented formula evaluated at the returned P.
    EXPECT_NEAR(s.relative_residual, riccati_relative_residual(A, B, Q, R, s.P), 1e-15) << name;
    // Symmetric positive semi-definite, as documented.
    EXPECT_EQ(s.P, s.P.transpose()) << name;
    EXPECT_GE(min_symmetric_eigenvalue(s.P), -1e-9 * s.P.norm()) << name;
    // scipy's P solves the equation to the same standard under our residual definition,
    // which checks riccati_relative_residual against an independent solution.
    EXPECT_LT(riccati_relative_residual(A, B, Q, R, P_ref), 1e-8) << name;
  }
}

TEST(Riccati, ResidualByHand) {
  // A = B = Q = R = 1 at P = 1: rhs = 1 + (1 − 1·(1 + 1)⁻¹·1) = 1.5, so ‖P − rhs‖/max(1, ‖P‖)
  // = 0.5. At P = 2: rhs = 1 + 2 − 4/3 = 5/3, residual |2 − 5/3| / 2 = 1/6.
  const Matrix one = scalar(1.0);
  EXPECT_NEAR(riccati_relative_residual(one, one, one, one, scalar(1.0)), 0.5, 1e-15);
  EXPECT_NEAR(riccati_relative_residual(one, one, one, one, scalar(2.0)), 1.0 / 6.0, 1e-15);
  // The golden ratio solves P² − P − 1 = 0, the scalar DARE for A = B = Q = R = 1.
  EXPECT_LT(riccati_relative_residual(one, one, one, one, scalar((1.0 + std::sqrt(5.0)) / 2.0)),
            1e-15);
}

TEST(Riccati, NonStabilisablePairIsRejected) {
  // A = diag(2, 0.5), B = [0; 1]: the unstable mode 2 cannot be reached from the input.
  const Matrix A = Vector{{2.0, 0.5}}.asDiagonal();
  const Matrix B = (Matrix(2, 1) << 0.0, 1.0).finished();
  EXPECT_FALSE(is_stabilisable(A, B));
  EXPECT_EQ(rejected_field(A, B, Matrix::Identity(2, 2), scalar(1.0)), "A, B");
  // A mode on the unit circle counts as unstable (PBH test for |λ| ≥ 1).
  const Matrix A_circle = Vector{{1.0, 0.5}}.asDiagonal();
  EXPECT_FALSE(is_stabilisable(A_circle, B));
  EXPECT_EQ(rejected_field(A_circle, B, Matrix::Identity(2, 2), scalar(1.0)), "A, B");
}

TEST(Riccati, StabilisabilityTest) {
  const Matrix B = (Matrix(2, 1) << 0.0, 1.0).finished();
  // Uncontrollable but stable mode (0.5): stabilisable.
  EXPECT_TRUE(is_stabilisable(Vector{{0.5, 2.0}}.asDiagonal(), B));
  // Coupled: the input reaches mode 2 through the (0,1) entry.
  Matrix A(2, 2);
  A << 2.0, 1.0, 0.0, 0.5;
  EXPECT_TRUE(is_stabilisable(A, B));
  // An unstable complex pair 1.1·e^{±0.7i} reached through one input is stabilisable; the same
  // pair behind a zero column of B is not.
  Matrix rotation = Matrix::Zero(3, 3);
  rotation.topLeftCorner(2, 2) << 1.1 * std::cos(0.7), -1.1 * std::sin(0.7), 1.1 * std::sin(0.7),
      1.1 * std::cos(0.7);
  rotation(2, 2) = 0.3;
  EXPECT_TRUE(is_stabilisable(rotation, (Matrix(3, 1) << 1.0, 0.0, 0.0).finished()));
  EXPECT_FALSE(is_stabilisable(rotation, (Matrix(3, 1) << 0.0, 0.0, 1.0).finished()));
}

TEST(Riccati, UnobservableUnstableModeWithZeroWeightIsAClearModelError) {
  // A = diag(1.5, 0.5), B = I, Q = diag(0, 1), R = I. The pair (A, B) is stabilisable, and a
  // stabilising DARE solution does exist: the problem decouples, and the scalar A = 1.5,
  // B = 1, Q = 0, R = 1 has the two solutions P = 0 and P = A² − 1 = 1.25 (closed form
  // above), the latter stabilising (A − BL = 1.5/2.25 = 2/3). The solver does not find it: SDA
  // started at H₀ = Q keeps H_k ≡ 0 on an unweighted mode (every update of H is a multiple
  // of H), so it converges to the non-stabilising P = 0, whose gain leaves the mode at 1.5.
  // The header documents exactly this case ("fails when (A, Q^½) has an unstable
  // unobservable mode"); what is checked is that the failure is a ModelError that says so,
  // not a silently unstable design.
  const Matrix A = Vector{{1.5, 0.5}}.asDiagonal();
  const Matrix I = Matrix::Identity(2, 2);
  const Matrix Q = Vector{{0.0, 1.0}}.asDiagonal();
  ASSERT_TRUE(is_stabilisable(A, I));
  try {
    solve_discrete_riccati(A, I, Q, I);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "A, Q");
    EXPECT_NE(std::string(e.what()).find("detectable"), std::string::npos) << e.what();
  }
  // Both scalar solutions really solve the equation: the rejection is not about existence.
  const Matrix one = scalar(1.0);
  EXPECT_LT(riccati_relative_residual(scalar(1.5), one, scalar(0.0), one, scalar(1.25)), 1e-15);
  EXPECT_LT(riccati_relative_residual(scalar(1.5), one, scalar(0.0), one, scalar(0.0)), 1e-15);
  EXPECT_EQ(scalar_dare(1.5, 1.0, 0.0, 1.0), 1.25);
  // With any positive weight on the mode, (A, Q^½) is detectable and the stabilising
  // solution is found; it tends to 1.25 as the weight goes to 0 (closed form).
  const Matrix Q_small = Vector{{1e-8, 1.0}}.asDiagonal();
  const RiccatiSolution s = solve_discrete_riccati(A, I, Q_small, I);
  EXPECT_NEAR(s.P(0, 0), scalar_dare(1.5, 1.0, 1e-8, 1.0), 1e-10);
  EXPECT_NEAR(s.P(0, 0), 1.25, 1e-7);
  EXPECT_NEAR(s.P(1, 1), scalar_dare(0.5, 1.0, 1.0, 1.0), 1e-12);
}

TEST(Riccati, UnweightedModeOnUnitCircleHasNoStabilisingSolution) {
  // A = 1, B = 1, Q = 0, R = 1: P(1 + P) = P has the single solution P = 0, whose gain 0
  // leaves the mode at 1. No stabilising solution exists, so ModelError.
  const Matrix one = scalar(1.0);
  EXPECT_EQ(rejected_field(one, one, scalar(0.0), one), "A, Q");
}

TEST(Riccati, StableSystemWithoutStateWeightGivesZero) {
  // Q = 0 and A stable: P = 0 is the stabilising solution (no control effort is worth it).
  const Matrix A = (Matrix(2, 2) << 0.5, 0.2, 0.0, -0.3).finished();
  const RiccatiSolution s =
      solve_discrete_riccati(A, Matrix::Identity(2, 1), Matrix::Zero(2, 2), scalar(1.0));
  EXPECT_EQ(s.P, Matrix::Zero(2, 2));
}

TEST(Riccati, RejectsBadDimensionsAndIndefiniteR) {
  const Matrix A = Vector{{1.2, 0.8}}.asDiagonal();  // mode 0.8 is not reached by B
  const Matrix B = Matrix::Identity(2, 1);
  const Matrix Q = Matrix::Identity(2, 2);
  const Matrix R = scalar(1.0);
  EXPECT_EQ(rejected_field(A, B, Q, R), "");
  EXPECT_EQ(rejected_field(Matrix::Identity(2, 3), B, Q, R), "A");
  EXPECT_EQ(rejected_field(Matrix(0, 0), Matrix(0, 1), Matrix(0, 0), R), "A");
  EXPECT_EQ(rejected_field(A, Matrix::Identity(3, 1), Q, R), "B");
  EXPECT_EQ(rejected_field(A, Matrix(2, 0), Q, Matrix(0, 0)), "B");
  EXPECT_EQ(rejected_field(A, B, Matrix::Identity(3, 3), R), "Q");
  EXPECT_EQ(rejected_field(A, B, Q, Matrix::Identity(2, 2)), "R");
  EXPECT_EQ(rejected_field(A, B, Q, scalar(0.0)), "R");
  EXPECT_EQ(rejected_field(A, B, Q, scalar(-1.0)), "R");
}

}  // namespace
}  // namespace ncsmac
