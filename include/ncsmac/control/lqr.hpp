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
  // M = Lᵀ(BᵀPB + R)L, n×n: with u = −L x̂ the stage cost exceeds the full-information one by
  // eᵀMe in expectation, e = x − x̂ (docs/control.md); ErrorModel's control cost weight.
  Matrix control_cost_weight;
  double closed_loop_spectral_radius = 0;  // ρ(A − B L) < 1
  double open_loop_spectral_radius = 0;    // ρ(A)
  double riccati_relative_residual = 0;
  RiccatiMethod riccati_method = RiccatiMethod::doubling;  // the solver that found P
  int riccati_iterations = 0;  // doubling steps, or Newton steps after the Schur method
};

// Throws ModelError when the Riccati equation has no stabilising solution (see riccati.hpp:
// (A, B) not stabilisable, or an unweighted mode on the unit circle such as A = 1, Q = 0).
LqrDesign design_lqr(const LtiSystem& system);

}  // namespace ncsmac
