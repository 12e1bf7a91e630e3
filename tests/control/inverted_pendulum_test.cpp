// Tests for src/control/inverted_pendulum.cpp: the linearised cart-pole of the paper's case
// study ("A Real-Life Application Case Study"), its exact 100 Hz zero-order hold against
// scipy (zoh.toml, case pendulum_physical), and the paper's printed Ã, B̃, Σ̃, Q, R.
#include "ncsmac/control/inverted_pendulum.hpp"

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

const toml::table& zoh_pendulum_case() {
  static const toml::table fixture = toml::parse_file(fixture_path("control/zoh.toml"));
  for (const toml::node& node : *fixture["case"].as_array()) {
    const toml::table& c = *node.as_table();
    if (c["name"].value<std::string>() == "pendulum_physical") return c;
  }
  throw std::runtime_error("zoh.toml has no pendulum_physical case");
}

const toml::table& dare_case(const std::string& name) {
  static const toml::table fixture = toml::parse_file(fixture_path("control/dare.toml"));
  for (const toml::node& node : *fixture["case"].as_array()) {
    const toml::table& c = *node.as_table();
    if (c["name"].value<std::string>() == name) return c;
  }
  throw std::runtime_error("dare.toml has no case " + name);
}

// Independent derivation (as in the fixture script): write the two equations of motion as
// Mass · [ξ̈, φ̈] = F_x x + F_u u and solve the 2×2 system numerically.
ContinuousModel mass_matrix_model(const PendulumParameters& p) {
  const double M = p.cart_mass_kg, m = p.pendulum_mass_kg, b = p.cart_friction_n_s_per_m;
  const double l = p.length_to_com_m, I = p.inertia_kg_m2, g = p.gravity_m_per_s2;
  Matrix mass(2, 2);
  mass << M + m, -m * l, -m * l, I + m * l * l;
  Matrix f_x = Matrix::Zero(2, 4);
  f_x(0, 1) = -b;
  f_x(1, 2) = m * g * l;
  const Matrix f_u = (Matrix(2, 1) << 1.0, 0.0).finished();
  const Matrix acc_x = mass.partialPivLu().solve(f_x);
  const Matrix acc_u = mass.partialPivLu().solve(f_u);
  ContinuousModel model{Matrix::Zero(4, 4), Matrix::Zero(4, 1)};
  model.A(0, 1) = 1.0;
  model.A(2, 3) = 1.0;
  model.A.row(1) = acc_x.row(0);
  model.A.row(3) = acc_x.row(1);
  model.B(1, 0) = acc_u(0, 0);
  model.B(3, 0) = acc_u(1, 0);
  return model;
}

TEST(InvertedPendulum, DefaultParametersAreThePapersTable) {
  const PendulumParameters p;
  const toml::table& c = zoh_pendulum_case();
  EXPECT_EQ(p.cart_mass_kg, c["M"].value<double>().value());
  EXPECT_EQ(p.pendulum_mass_kg, c["m"].value<double>().value());
  EXPECT_EQ(p.cart_friction_n_s_per_m, c["b"].value<double>().value());
  EXPECT_EQ(p.length_to_com_m, c["l"].value<double>().value());
  EXPECT_EQ(p.inertia_kg_m2, c["I"].value<double>().value());
  EXPECT_EQ(p.gravity_m_per_s2, c["g"].value<double>().value());
}

TEST(InvertedPendulum, ContinuousModelMatchesFixture) {
  // The fixture's A_c, B_c come from a numerical solve of the mass matrix; agreement to a few
  // ulps of the O(30) entries confirms the closed-form elimination in the source.
  const ContinuousModel model = inverted_pendulum_continuous(PendulumParameters{});
  const toml::table& c = zoh_pendulum_case();
  EXPECT_LT(relative_difference(model.A, fixture_matrix(c["Ac"])), 1e-14);
  EXPECT_LT(relative_difference(model.B, fixture_matrix(c["Bc"])), 1e-14);
}

TEST(InvertedPendulum, ContinuousModelMatchesMassMatrixSolveForOtherParameters) {
  PendulumParameters p;
  p.cart_mass_kg = 1.3;
  p.pendulum_mass_kg = 0.45;
  p.cart_friction_n_s_per_m = 0.7;
  p.length_to_com_m = 0.55;
  p.inertia_kg_m2 = 0.02;
  p.gravity_m_per_s2 = 9.80665;
  const ContinuousModel model = inverted_pendulum_continuous(p);
  const ContinuousModel reference = mass_matrix_model(p);
  EXPECT_LT(relative_difference(model.A, reference.A), 1e-14);
  EXPECT_LT(relative_difference(model.B, reference.B), 1e-14);
  // No friction is allowed (b ≥ 0) and decouples ξ̇ from the rest.
  p.cart_friction_n_s_per_m = 0.0;
  const ContinuousModel frictionless = inverted_pendulum_continuous(p);
  EXPECT_EQ(frictionless.A(1, 1), 0.0);
  EXPECT_EQ(frictionless.A(3, 1), 0.0);
}

TEST(InvertedPendulum, HundredHertzHoldMatchesScipy) {
  // Same tolerance argument as zero_order_hold_test: both are Padé expm evaluations.
  const ContinuousModel model = inverted_pendulum_continuous(PendulumParameters{});
  const DiscreteModel discrete = zero_order_hold(model.A, model.B, 0.01);
  const toml::table& c = zoh_pendulum_case();
  EXPECT_EQ(c["sample_period_s"].value<double>().value(), 0.01);
  EXPECT_LT(relative_difference(discrete.A, fixture_matrix(c["Ad"])), 1e-12);
  EXPECT_LT(relative_difference(discrete.B, fixture_matrix(c["Bd"])), 1e-12);
}

TEST(InvertedPendulum, RejectsNonPhysicalParameters) {
  const auto field_for = [](auto mutate) -> std::string {
    PendulumParameters p;
    mutate(p);
    try {
      inverted_pendulum_continuous(p);
    } catch (const ModelError& e) {
      return e.field();
    }
    return "";
  };
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.cart_mass_kg = 0.0; }), "M");
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.pendulum_mass_kg = -0.2; }), "m");
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.length_to_com_m = kNan; }), "l");
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.inertia_kg_m2 = 0.0; }), "I");
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.gravity_m_per_s2 = -9.81; }), "g");
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.cart_friction_n_s_per_m = -0.1; }), "b");
  EXPECT_EQ(field_for([](PendulumParameters& p) { p.cart_friction_n_s_per_m = kNan; }), "b");
  EXPECT_EQ(field_for([](PendulumParameters&) {}), "");
}

TEST(InvertedPendulum, PrintedMatricesAreThePapersValues) {
  // The fixture script typed the paper's printed Ã, B̃, Q, R and Σ̃ in independently.
  const toml::table& c = dare_case("pendulum_printed");
  EXPECT_EQ(paper_pendulum_A(), fixture_matrix(c["A"]));
  EXPECT_EQ(paper_pendulum_B(), fixture_matrix(c["B"]));
  EXPECT_EQ(paper_pendulum_Q(), fixture_matrix(c["Q"]));
  EXPECT_EQ(paper_pendulum_R(), fixture_matrix(c["R"]));
  const Matrix sigma = Vector{{6.4e-7, 4.9e-7, 2.742e-5, 4.874e-5}}.asDiagonal();
  EXPECT_EQ(paper_pendulum_sigma(), sigma);
}

TEST(InvertedPendulum, PrintedMatricesVersusExactHold) {
  // Documents the known discrepancy between the paper's printed Ã and the exact 10 ms
  // zero-order hold of its printed physical parameters (0-based indices below):
  //  - (1,2) and (3,2), the gravity coupling into the velocities, differ by 29 % and 7 %;
  //    (3,1) (friction into φ̈) also differs, by 8 %;
  //  - the diagonal (1,1), (2,2), (3,3) differs by 1–2 units of the printed 4th decimal
  //    (< 0.02 % relative);
  //  - the remaining 10 entries round to the printed 4-decimal values (|Δ| ≤ 0.5e-4).
  // B̃ rounds to the printed values everywhere. Any change to either side shows up here.
  const ContinuousModel model = inverted_pendulum_continuous(PendulumParameters{});
  const DiscreteModel exact = zero_order_hold(model.A, model.B, 0.01);
  const Matrix printed = paper_pendulum_A();
  constexpr double kHalfDigit = 0.5e-4 + 1e-12;  // rounding to 4 decimals, plus slack
  for (Eigen::Index i = 0; i < 4; ++i) {
    for (Eigen::Index j = 0; j < 4; ++j) {
      const double diff = std::abs(printed(i, j) - exact.A(i, j));
      const bool large = (i == 1 && j == 2) || (i == 3 && j == 2) || (i == 3 && j == 1);
      const bool diagonal = i == j && i > 0;
      if (large) {
        EXPECT_GT(diff, 0.05 * std::abs(exact.A(i, j))) << i << "," << j;
      } else if (diagonal) {
        EXPECT_GT(diff, kHalfDigit) << i << "," << j;
        EXPECT_LT(diff, 2e-4) << i << "," << j;
        EXPECT_LT(diff, 2e-4 * std::abs(exact.A(i, j))) << i << "," << j;
      } else {
        EXPECT_LE(diff, kHalfDigit) << i << "," << j;
      }
    }
  }
  const Matrix printed_B = paper_pendulum_B();
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_LE(std::abs(printed_B(i, 0) - exact.B(i, 0)), kHalfDigit) << i;
  }
}

}  // namespace
}  // namespace ncsmac
