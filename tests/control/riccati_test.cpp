// Tests for src/control/riccati.cpp: the stabilising solution of paper eq. riccati,
//   P = Q + Aᵀ(P − PB(R + BᵀPB)⁻¹BᵀP)A,
// against the scalar closed form, scipy (tests/fixtures/control/dare.toml), and the
// documented ModelError preconditions; both methods (doubling and Schur) and the choice
// between them.
#include "ncsmac/control/riccati.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <string>
#include <vector>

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
    EXPECT_EQ(s.method, RiccatiMethod::doubling) << c.A;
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
  // Schur solver and ours are both backward stable, so they agree to about cond(DARE)·ε; the
  // worst case here (the pendulum, ‖P‖ ≈ 3e5 with entries spanning 4 decades) is conditioned
  // well below 1e6, giving < 1e-10. A wrong P (e.g. a non-stabilising root) is off by O(1).
  // Each case is solved by solve_discrete_riccati (which must pick doubling, except where an
  // unstable mode has no state weight and only the Schur method finds P) and by the Schur
  // method alone, so both methods are checked on every case.
  const toml::table fixture = toml::parse_file(fixture_path("control/dare.toml"));
  const toml::array& cases = *fixture["case"].as_array();
  ASSERT_EQ(cases.size(), 23U);
  int unweighted = 0;
  for (const toml::node& node : cases) {
    const toml::table& c = *node.as_table();
    const std::string name = c["name"].value<std::string>().value();
    const bool needs_schur = c["unweighted_unstable_mode"].value_or(false);
    unweighted += needs_schur ? 1 : 0;
    const Matrix A = fixture_matrix(c["A"]);
    const Matrix B = fixture_matrix(c["B"]);
    const Matrix Q = fixture_matrix(c["Q"]);
    const Matrix R = fixture_matrix(c["R"]);
    const Matrix P_ref = fixture_matrix(c["P"]);
    const RiccatiSolution chosen = solve_discrete_riccati(A, B, Q, R);
    EXPECT_EQ(chosen.method, needs_schur ? RiccatiMethod::schur : RiccatiMethod::doubling)
        << name;
    if (needs_schur) {
      EXPECT_THROW(solve_discrete_riccati_doubling(A, B, Q, R), ModelError) << name;
    }
    const RiccatiSolution schur = solve_discrete_riccati_schur(A, B, Q, R);
    EXPECT_EQ(schur.method, RiccatiMethod::schur) << name;
    for (const RiccatiSolution* s : {&chosen, &schur}) {
      const std::string what = name + " (" + ncsmac::name(s->method) + ")";
      EXPECT_LT(relative_difference(s->P, P_ref), 1e-9) << what;
      EXPECT_LT(s->relative_residual, 1e-8) << what;
      // The reported residual is the documented formula evaluated at the returned P.
      EXPECT_NEAR(s->relative_residual, riccati_relative_residual(A, B, Q, R, s->P), 1e-15)
          << what;
      // Symmetric positive semi-definite, as documented.
      EXPECT_EQ(s->P, s->P.transpose()) << what;
      EXPECT_GE(min_symmetric_eigenvalue(s->P), -1e-9 * s->P.norm()) << what;
      // Stabilising, with the closed-loop radius scipy's P gives (1e-8: see lqr_test).
      const Matrix L = (R + B.transpose() * s->P * B).ldlt().solve(B.transpose() * s->P * A);
      const double radius = spectral_radius(A - B * L);
      EXPECT_LT(radius, 1.0) << what;
      EXPECT_NEAR(radius, c["closed_loop_spectral_radius"].value<double>().value(), 1e-8)
          << what;
    }
    // scipy's P solves the equation to the same standard under our residual definition,
    // which checks riccati_relative_residual against an independent solution.
    EXPECT_LT(riccati_relative_residual(A, B, Q, R, P_ref), 1e-8) << name;
  }
  EXPECT_EQ(unweighted, 6);
}

TEST(Riccati, WithoutStateWeightTheClosedLoopMirrorsTheUnstableModes) {
  // Q = 0: the cheapest stabilising control moves each unstable eigenvalue λ of A to 1/λ̄ and
  // leaves the stable ones (the minimum-energy solution; for the scalar case P = A² − 1 and
  // A − BL = 1/A). An independent closed form for the closed-loop spectrum: its sorted moduli
  // are compared with those of A's eigenvalues, inverted where |λ| > 1. 1e-9: the spectrum
  // of a non-defective matrix moves by cond(V)·ε‖A‖, and these are far from defective.
  const toml::table fixture = toml::parse_file(fixture_path("control/dare.toml"));
  int checked = 0;
  for (const toml::node& node : *fixture["case"].as_array()) {
    const toml::table& c = *node.as_table();
    const Matrix Q = fixture_matrix(c["Q"]);
    if (Q.cwiseAbs().maxCoeff() != 0.0) continue;
    const Matrix A = fixture_matrix(c["A"]);
    const Matrix B = fixture_matrix(c["B"]);
    const Matrix R = fixture_matrix(c["R"]);
    const RiccatiSolution s = solve_discrete_riccati(A, B, Q, R);
    const Matrix L = (R + B.transpose() * s.P * B).ldlt().solve(B.transpose() * s.P * A);
    const auto moduli = [](const Matrix& M, bool mirror) {
      std::vector<double> out;
      const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Matrix>(M, false).eigenvalues();
      for (const std::complex<double> lambda : eigenvalues) {
        const double modulus = std::abs(lambda);
        out.push_back(mirror && modulus > 1.0 ? 1.0 / modulus : modulus);
      }
      std::sort(out.begin(), out.end());
      return out;
    };
    const std::vector<double> expected = moduli(A, true);
    const std::vector<double> actual = moduli(A - B * L, false);
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < actual.size(); ++i) {
      EXPECT_NEAR(actual[i], expected[i], 1e-9) << c["name"].value<std::string>().value();
    }
    ++checked;
  }
  EXPECT_EQ(checked, 3);  // unweighted_scalar, unweighted_singular_a, unweighted_all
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

TEST(Riccati, UnweightedUnstableModeIsSolvedByTheSchurMethod) {
  // A = diag(1.5, 0.5), B = I, Q = diag(0, 1), R = I decouples: the scalar A = 1.5, B = 1,
  // Q = 0, R = 1 has the two solutions P = 0 and P = A² − 1 = 1.25 (closed form above), the
  // latter stabilising (A − BL = 1.5/2.25 = 2/3). Doubling started at H₀ = Q keeps H_k ≡ 0 on
  // the unweighted mode (every update of H is a multiple of H), so it converges to the
  // non-stabilising P = 0 and says so; solve_discrete_riccati then takes the Schur method.
  const Matrix A = Vector{{1.5, 0.5}}.asDiagonal();
  const Matrix I = Matrix::Identity(2, 2);
  const Matrix Q = Vector{{0.0, 1.0}}.asDiagonal();
  ASSERT_TRUE(is_stabilisable(A, I));
  try {
    solve_discrete_riccati_doubling(A, I, Q, I);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "A, Q");
    EXPECT_NE(std::string(e.what()).find("detectable"), std::string::npos) << e.what();
  }
  const RiccatiSolution s = solve_discrete_riccati(A, I, Q, I);
  EXPECT_EQ(s.method, RiccatiMethod::schur);
  // Exact to rounding after the Newton refinement: 1e-13 absolute on entries of order 1.
  EXPECT_NEAR(s.P(0, 0), 1.25, 1e-13);
  EXPECT_NEAR(s.P(1, 1), scalar_dare(0.5, 1.0, 1.0, 1.0), 1e-13);
  EXPECT_NEAR(s.P(0, 1), 0.0, 1e-13);
  EXPECT_LT(s.relative_residual, 1e-14);
  // The brief's scalar case, and the same against the closed form at other unweighted
  // unstable scalars (P = (A² − 1)R/B²).
  for (const double a : {1.5, -1.5, 1.01, 3.0, 20.0}) {
    for (const double b : {1.0, -0.5, 4.0}) {
      const RiccatiSolution r = solve_discrete_riccati(scalar(a), scalar(b), scalar(0.0), scalar(2.0));
      const double expected = scalar_dare(a, b, 0.0, 2.0);
      EXPECT_NEAR(expected, (a * a - 1.0) * 2.0 / (b * b), 1e-12 * expected) << a << " " << b;
      EXPECT_NEAR(r.P(0, 0), expected, 1e-12 * expected) << a << " " << b;
      EXPECT_EQ(r.method, RiccatiMethod::schur) << a;
    }
  }
  // With a positive weight on the mode, (A, Q^½) is detectable and doubling finds the
  // stabilising solution; it tends to 1.25 as the weight goes to 0 (closed form).
  const Matrix Q_small = Vector{{1e-8, 1.0}}.asDiagonal();
  const RiccatiSolution d = solve_discrete_riccati(A, I, Q_small, I);
  EXPECT_EQ(d.method, RiccatiMethod::doubling);
  EXPECT_NEAR(d.P(0, 0), scalar_dare(1.5, 1.0, 1e-8, 1.0), 1e-10);
  EXPECT_NEAR(d.P(0, 0), 1.25, 1e-7);
}

TEST(Riccati, SchurMethodAgreesWithTheScalarClosedForm) {
  // The Schur method alone on the scalar cases of ScalarClosedForm (and the singular A = 0),
  // 1e-11 as there: Newton's refinement leaves a residual of a few ulps.
  struct Case {
    double A, B, Q, R;
  };
  for (const Case c : {Case{1.0, 1.0, 100.0, 1.0}, Case{1.2, 1.0, 100.0, 1.0},
                       Case{-0.7, 2.0, 3.0, 0.5}, Case{2.5, -0.3, 1.0, 10.0},
                       Case{10.0, 1.0, 1.0, 1.0}, Case{1.5, 1.0, 1e-6, 1.0},
                       Case{0.5, 1.0, 0.0, 1.0}, Case{0.0, 1.0, 2.0, 1.0}}) {
    const RiccatiSolution s =
        solve_discrete_riccati_schur(scalar(c.A), scalar(c.B), scalar(c.Q), scalar(c.R));
    const double P = scalar_dare(c.A, c.B, c.Q, c.R);
    EXPECT_NEAR(s.P(0, 0), P, 1e-11 * std::max(1.0, P)) << "A=" << c.A << " Q=" << c.Q;
  }
}

TEST(Riccati, UnweightedModeOnUnitCircleHasNoStabilisingSolution) {
  // A = 1, B = 1, Q = 0, R = 1: P(1 + P) = P has the single solution P = 0, whose gain 0
  // leaves the mode at 1. No stabilising solution exists, so ModelError from both methods:
  // the Schur method sees the pencil's double eigenvalue at 1 on the unit circle.
  const Matrix one = scalar(1.0);
  EXPECT_EQ(rejected_field(one, one, scalar(0.0), one), "A, Q");
  try {
    solve_discrete_riccati_schur(one, one, scalar(0.0), one);
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "A, Q");
    EXPECT_NE(std::string(e.what()).find("unit circle"), std::string::npos) << e.what();
  }
  // A rotation on the unit circle without weight, beside a weighted stable mode: the same.
  Matrix A = Matrix::Zero(3, 3);
  A.topLeftCorner(2, 2) << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
  A(2, 2) = 0.5;
  EXPECT_EQ(rejected_field(A, Matrix::Identity(3, 3), Vector{{0.0, 0.0, 1.0}}.asDiagonal(),
                           Matrix::Identity(3, 3)),
            "A, Q");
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
  // The Schur method makes the same checks.
  EXPECT_THROW(solve_discrete_riccati_schur(A, B, Q, scalar(0.0)), ModelError);
  EXPECT_THROW(solve_discrete_riccati_schur(A, Matrix::Identity(3, 1), Q, R), ModelError);
}

TEST(Riccati, MethodNames) {
  EXPECT_STREQ(name(RiccatiMethod::doubling), "doubling");
  EXPECT_STREQ(name(RiccatiMethod::schur), "schur");
}

}  // namespace
}  // namespace ncsmac
