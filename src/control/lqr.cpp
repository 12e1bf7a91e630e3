#include "ncsmac/control/lqr.hpp"

namespace ncsmac {

LqrDesign design_lqr(const LtiSystem& system) {
  const Matrix& A = system.A();
  const Matrix& B = system.B();
  const RiccatiSolution riccati = solve_discrete_riccati(A, B, system.Q(), system.R());
  LqrDesign design;
  design.P = riccati.P;
  design.L = (system.R() + B.transpose() * riccati.P * B).ldlt().solve(B.transpose() * riccati.P * A);
  const Matrix input_weight = system.R() + B.transpose() * riccati.P * B;
  const Matrix weight = design.L.transpose() * input_weight * design.L;
  design.control_cost_weight = 0.5 * (weight + weight.transpose());
  design.closed_loop_spectral_radius = spectral_radius(A - B * design.L);
  design.open_loop_spectral_radius = spectral_radius(A);
  design.riccati_relative_residual = riccati.relative_residual;
  design.riccati_method = riccati.method;
  design.riccati_iterations = riccati.iterations;
  return design;
}

}  // namespace ncsmac
