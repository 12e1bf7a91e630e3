// The paper's case-study plant (section "A Real-Life Application Case Study"): a pendulum on
// a motorised cart, linearised around the upright equilibrium, state x = [ξ, ξ̇, φ, φ̇]
// (cart position m, velocity m/s, angle rad, angular rate rad/s), input u = force on the cart N:
//   (I + m l²) φ̈ − m g l φ = m l ξ̈
//   (M + m) ξ̈ + b ξ̇ − m l φ̈ = u
#pragma once

#include "ncsmac/control/zero_order_hold.hpp"

namespace ncsmac {

struct PendulumParameters {
  double cart_mass_kg = 0.5;           // M
  double pendulum_mass_kg = 0.2;       // m
  double cart_friction_n_s_per_m = 0.1;  // b
  double length_to_com_m = 0.3;        // l
  double inertia_kg_m2 = 0.006;        // I
  double gravity_m_per_s2 = 9.81;      // g
};

struct ContinuousModel {
  Matrix A;
  Matrix B;
};

// ẋ = A_c x + B_c u for the parameters (the paper's table by default). Throws ModelError for
// non-positive masses, length, inertia or gravity, or negative friction.
ContinuousModel inverted_pendulum_continuous(const PendulumParameters& parameters);

// The paper's printed 100 Hz discrete matrices Ã, B̃ and noise covariance Σ̃. Ã is not the
// zero-order hold of the printed physical parameters: entries (1,2), (3,2) and (3,1)
// (0-based) differ by 29 %, 7 % and 8 %, the diagonal by 1–2 units of the 4th decimal; B̃
// agrees to its 4 decimals. Reproduction uses the printed values, the physical path is exact.
Matrix paper_pendulum_A();
Matrix paper_pendulum_B();
Matrix paper_pendulum_sigma();
// Q = diag(5000, 0, 100, 0), R = 1, as printed.
Matrix paper_pendulum_Q();
Matrix paper_pendulum_R();

}  // namespace ncsmac
