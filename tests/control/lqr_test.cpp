// Tests for src/control/lqr.cpp: the gain of paper eq. riccatisolution,
//   L* = (R + BᵀPB)⁻¹BᵀPA,
// the closed-loop spectral radius ρ(A − BL*) and the design's bookkeeping, against the
// scalar closed form and scipy (tests/fixtures/control/dare.toml).
#include "ncsmac/control/lqr.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <string>

#include "fixture_support.hpp"
#include "ncsmac/control/inverted_pendulum.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

using testing::fixture_matrix;
using testing::fixture_path;
using testing::relative_difference;

Matrix scalar(double v) { return Matrix::Constant(1, 1, v); }

LtiSystem system_of(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  // The noise covariance plays no part in the design.
  return LtiSystem(A, B, Matrix::Identity(A.rows(), A.rows()), Q, R);
}

TEST(Lqr, ScalarClosedForm) {
  // Scalar: P from the positive root of B²P² + bP − QR = 0 (b = R − QB² − A²R), then
  // L = ABP/(R + B²P) and A − BL = AR/(R + B²P). 1e-11: see riccati_test.
  struct Case {
    double A, B, Q, R;
  };
  for (const Case c : {Case{1.0, 1.0, 100.0, 1.0}, Case{1.1, 1.0, 100.0, 1.0},
                       Case{1.2, 1.0, 100.0, 1.0}, Case{-0.7, 2.0, 3.0, 0.5},
                       Case{2.5, -0.3, 1.0, 10.0}}) {
    const double b = c.R - c.Q * c.B * c.B - c.A * c.A * c.R;
    const double P = (-b + std::sqrt(b * b + 4.0 * c.B * c.B * c.Q * c.R)) / (2.0 * c.B * c.B);
    const double L = c.A * c.B * P / (c.R + c.B * c.B * P);
    const double closed = c.A * c.R / (c.R + c.B * c.B * P);
    const LqrDesign d = design_lqr(system_of(scalar(c.A), scalar(c.B), scalar(c.Q), scalar(c.R)));
    EXPECT_NEAR(d.P(0, 0), P, 1e-11 * std::abs(P)) << c.A;
    EXPECT_NEAR(d.L(0, 0), L, 1e-11 * std::abs(L)) << c.A;
    EXPECT_NEAR(d.closed_loop_spectral_radius, std::abs(closed), 1e-11) << c.A;
    EXPECT_EQ(d.open_loop_spectral_radius, std::abs(c.A)) << c.A;
    EXPECT_LT(d.riccati_relative_residual, 1e-8) << c.A;
    // M = Lᵀ(BᵀPB + R)L = L²(B²P + R) for scalars (docs/control.md).
    const double M = L * L * (c.B * c.B * P + c.R);
    EXPECT_NEAR(d.control_cost_weight(0, 0), M, 1e-10 * M) << c.A;
    EXPECT_EQ(d.riccati_method, RiccatiMethod::doubling) << c.A;
  }
}

TEST(Lqr, MatchesScipyOnEveryFixtureCase) {
  // P and L within 1e-9 relative (see riccati_test for the conditioning argument; L inherits
  // it through one well-conditioned solve with R + BᵀPB ≥ R > 0). The closed-loop spectral
  // radius is compared to 1e-8 absolute: eigenvalues of A − BL move by at most
  // (eigenvector condition)·‖ΔL‖‖B‖, and the closed loops here are not defective.
  const toml::table fixture = toml::parse_file(fixture_path("control/dare.toml"));
  for (const toml::node& node : *fixture["case"].as_array()) {
    const toml::table& c = *node.as_table();
    const std::string name = c["name"].value<std::string>().value();
    const Matrix A = fixture_matrix(c["A"]);
    const Matrix B = fixture_matrix(c["B"]);
    const Matrix Q = fixture_matrix(c["Q"]);
    const Matrix R = fixture_matrix(c["R"]);
    const LqrDesign d = design_lqr(system_of(A, B, Q, R));
    EXPECT_LT(relative_difference(d.P, fixture_matrix(c["P"])), 1e-9) << name;
    EXPECT_LT(relative_difference(d.L, fixture_matrix(c["L"])), 1e-9) << name;
    EXPECT_NEAR(d.closed_loop_spectral_radius,
                c["closed_loop_spectral_radius"].value<double>().value(), 1e-8)
        << name;
    EXPECT_LT(d.closed_loop_spectral_radius, 1.0) << name;
    EXPECT_LT(d.riccati_relative_residual, 1e-8) << name;
    // The gain solves (R + BᵀPB) L = BᵀPA (eq. riccatisolution) to rounding.
    const Matrix lhs = (R + B.transpose() * d.P * B) * d.L;
    const Matrix rhs = B.transpose() * d.P * A;
    EXPECT_LT(relative_difference(lhs, rhs), 1e-12 * std::max(1.0, rhs.cwiseAbs().maxCoeff()))
        << name;
    EXPECT_EQ(d.L.rows(), B.cols()) << name;
    EXPECT_EQ(d.L.cols(), A.rows()) << name;
  }
}

TEST(Lqr, PaperPendulumIsOpenLoopUnstableAndStabilised) {
  // The printed pendulum has an unstable mode (upright equilibrium, ρ(A) > 1); the design
  // stabilises it with ρ(A − BL) ≈ 0.9497 (scipy, dare.toml pendulum_printed).
  const LqrDesign d = design_lqr(LtiSystem(paper_pendulum_A(), paper_pendulum_B(),
                                           paper_pendulum_sigma(), paper_pendulum_Q(),
                                           paper_pendulum_R()));
  EXPECT_GT(d.open_loop_spectral_radius, 1.0);
  EXPECT_NEAR(d.closed_loop_spectral_radius, 0.9497275698778829, 1e-8);
}

TEST(Lqr, NonStabilisableSystemThrowsModelError) {
  const Matrix A = Vector{{2.0, 0.5}}.asDiagonal();
  const Matrix B = (Matrix(2, 1) << 0.0, 1.0).finished();
  try {
    design_lqr(system_of(A, B, Matrix::Identity(2, 2), scalar(1.0)));
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "A, B");
  }
}

}  // namespace
}  // namespace ncsmac
