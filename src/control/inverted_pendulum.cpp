#include "ncsmac/control/inverted_pendulum.hpp"

#include <cmath>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

ContinuousModel inverted_pendulum_continuous(const PendulumParameters& p) {
  const auto positive = [](const char* field, double value) {
    if (!(std::isfinite(value) && value > 0.0)) throw ModelError(field, "must be a finite number > 0");
  };
  positive("M", p.cart_mass_kg);
  positive("m", p.pendulum_mass_kg);
  positive("l", p.length_to_com_m);
  positive("I", p.inertia_kg_m2);
  positive("g", p.gravity_m_per_s2);
  if (!(std::isfinite(p.cart_friction_n_s_per_m) && p.cart_friction_n_s_per_m >= 0.0)) {
    throw ModelError("b", "must be a finite number >= 0");
  }
  const double M = p.cart_mass_kg;
  const double m = p.pendulum_mass_kg;
  const double b = p.cart_friction_n_s_per_m;
  const double l = p.length_to_com_m;
  const double g = p.gravity_m_per_s2;
  const double J = p.inertia_kg_m2 + m * l * l;  // inertia about the pivot
  // Eliminating φ̈ from the two equations of motion: D ξ̈ = J (u − b ξ̇) + m² g l² φ and
  // D φ̈ = m l (u − b ξ̇) + (M + m) m g l φ, with D = (M + m) J − m² l² > 0.
  const double D = (M + m) * J - m * m * l * l;
  ContinuousModel model{Matrix::Zero(4, 4), Matrix::Zero(4, 1)};
  model.A(0, 1) = 1.0;
  model.A(1, 1) = -J * b / D;
  model.A(1, 2) = m * m * g * l * l / D;
  model.A(2, 3) = 1.0;
  model.A(3, 1) = -m * l * b / D;
  model.A(3, 2) = (M + m) * m * g * l / D;
  model.B(1, 0) = J / D;
  model.B(3, 0) = m * l / D;
  return model;
}

Matrix paper_pendulum_A() {
  Matrix A(4, 4);
  A << 1, 0.01, 0.0001, 0,  //
      0, 0.9983, 0.0191, 0.0001,  //
      0, 0, 1.0017, 0.01,  //
      0, -0.0049, 0.3351, 1.0017;
  return A;
}

Matrix paper_pendulum_B() {
  Matrix B(4, 1);
  B << 0.0001, 0.0182, 0.0002, 0.0454;
  return B;
}

Matrix paper_pendulum_sigma() {
  return Vector{{6.4e-7, 4.9e-7, 2.742e-5, 4.874e-5}}.asDiagonal();
}

Matrix paper_pendulum_Q() { return Vector{{5000.0, 0.0, 100.0, 0.0}}.asDiagonal(); }

Matrix paper_pendulum_R() { return Matrix::Identity(1, 1); }

}  // namespace ncsmac
