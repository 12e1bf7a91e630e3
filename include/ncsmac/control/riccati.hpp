// The discrete algebraic Riccati equation of the LQR problem (paper eq. riccati):
//   P = Q + Aᵀ (P − P B (R + BᵀPB)⁻¹ BᵀP) A.
#pragma once

#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

struct RiccatiSolution {
  Matrix P;                     // the stabilising solution, symmetric positive semi-definite
  int iterations = 0;           // doubling steps taken
  double relative_residual = 0;  // ‖P − rhs(P)‖_F / max(1, ‖P‖_F)
};

// Solves for the stabilising P with the structure-preserving doubling algorithm (Chu, Fan,
// Lin, Wang 2004), which converges quadratically and needs only n×n solves. Preconditions
// checked, each a ModelError naming what failed:
//  - dimensions as in LtiSystem, R positive definite;
//  - (A, B) stabilisable (Popov–Belevitch–Hautus test on every eigenvalue |λ| ≥ 1);
//  - the iteration converges, the result's residual is below 1e-8 and A − B L is stable
//    (which fails when (A, Q^½) has an unstable unobservable mode).
RiccatiSolution solve_discrete_riccati(const Matrix& A, const Matrix& B, const Matrix& Q,
                                       const Matrix& R);

// True when every mode of A with |λ| ≥ 1 is controllable through B (PBH rank test).
bool is_stabilisable(const Matrix& A, const Matrix& B);

// ‖P − (Q + Aᵀ(P − PB(R + BᵀPB)⁻¹BᵀP)A)‖_F / max(1, ‖P‖_F).
double riccati_relative_residual(const Matrix& A, const Matrix& B, const Matrix& Q,
                                 const Matrix& R, const Matrix& P);

}  // namespace ncsmac
