// The loop's controller design: the infinite-horizon LQR gain L* = (R + BᵀPB)⁻¹BᵀPA
// (paper eq. riccatisolution) with P from the Riccati equation; the controller applies
// u[t] = −L* x̂[t] (paper eq. controllaw).
#pragma once

#include "ncsmac/control/lti_system.hpp"
#include "ncsmac/control/riccati.hpp"

namespace ncsmac {

struct LqrDesign {
  Matrix P;                               // Riccati solution, n×n
  Matrix L;                               // feedback gain, m×n
  double closed_loop_spectral_radius = 0;  // ρ(A − B L) < 1
  double open_loop_spectral_radius = 0;    // ρ(A)
  double riccati_relative_residual = 0;
  int riccati_iterations = 0;  // doubling steps
};

// Throws ModelError when the Riccati solver finds no stabilising solution (see riccati.hpp;
// this includes an unstable mode with zero state weight, e.g. A = 1.5, Q = 0, where a
// stabilising solution exists but the doubling iteration, started from Q, cannot reach it).
LqrDesign design_lqr(const LtiSystem& system);

}  // namespace ncsmac
