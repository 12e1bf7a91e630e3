// The discrete algebraic Riccati equation of the LQR problem (paper eq. riccati):
//   P = Q + Aᵀ (P − P B (R + BᵀPB)⁻¹ BᵀP) A.
#pragma once

#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

enum class RiccatiMethod {
  doubling,  // the structure-preserving doubling algorithm
  schur,     // the ordered Schur method on the symplectic pencil, refined by Newton steps
};

// "doubling", "schur".
const char* name(RiccatiMethod method);

struct RiccatiSolution {
  Matrix P;                      // the stabilising solution, symmetric positive semi-definite
  RiccatiMethod method = RiccatiMethod::doubling;  // the method that found it
  int iterations = 0;            // doubling steps, or Newton steps after the Schur method
  double relative_residual = 0;  // ‖P − rhs(P)‖_F / max(1, ‖P‖_F)
};

// Solves for the stabilising P: with the doubling method where it finds it (every (A, Q^½)
// detectable, so every loop of the paper), and with the Schur method where doubling converges
// to a non-stabilising solution or not at all (an unstable mode without state weight, e.g.
// A = 1.5, B = 1, Q = 0, R = 1, whose stabilising solution is P = 1.25). Preconditions
// checked, each a ModelError naming what failed:
//  - dimensions as in LtiSystem, R positive definite;
//  - (A, B) stabilisable (Popov–Belevitch–Hautus test on every eigenvalue |λ| ≥ 1);
//  - a stabilising solution exists: none does when (A, Q^½) has an unobservable mode on the
//    unit circle (A = 1, Q = 0); the field is then "A, Q".
RiccatiSolution solve_discrete_riccati(const Matrix& A, const Matrix& B, const Matrix& Q,
                                       const Matrix& R);

// The structure-preserving doubling algorithm (Chu, Fan, Lin, Wang 2004): quadratic
// convergence, only n×n solves. Started from Q it converges to the stabilising solution when
// (A, Q^½) is detectable; otherwise to another solution or not at all, and then this throws
// (convergence, a residual above 1e-8, or A − BL not stable: field "A, Q", "is (A, Q^1/2)
// detectable?"). The checks of solve_discrete_riccati first.
RiccatiSolution solve_discrete_riccati_doubling(const Matrix& A, const Matrix& B,
                                                const Matrix& Q, const Matrix& R);

// The Schur method (Laub 1979; Pappas, Laub, Sandell 1980) on the 2n×2n symplectic pencil
//   [A 0; −Q I] v = λ [I G; 0 Aᵀ] v,   G = B R⁻¹ Bᵀ,
// whose eigenvalues come in pairs λ, 1/λ and whose stable deflating subspace (|λ| < 1) is
// spanned by [I; P]. A need not be invertible: the pencil is turned into the matrix
// T = (L − μM)⁻¹M (eigenvalues 1/(λ − μ), λ = ∞ going to 0) for a real μ at which L − μM is
// best conditioned; an ordered complex Schur form of T (control/ordered_schur.hpp) gives an
// orthonormal basis [U₁; U₂] of the stable subspace and P = U₂U₁⁻¹. Newton (Hewer 1971)
// steps from that stabilising P then refine it while the residual falls. Throws ModelError
// "A, Q" when an eigenvalue of the pencil lies within 1e-6 of the unit circle in modulus
// (no stabilising solution, or one too close to the boundary to be told apart from none),
// and the checks of solve_discrete_riccati first.
RiccatiSolution solve_discrete_riccati_schur(const Matrix& A, const Matrix& B, const Matrix& Q,
                                             const Matrix& R);

// True when every mode of A with |λ| ≥ 1 is controllable through B (PBH rank test).
bool is_stabilisable(const Matrix& A, const Matrix& B);

// ‖P − (Q + Aᵀ(P − PB(R + BᵀPB)⁻¹BᵀP)A)‖_F / max(1, ‖P‖_F).
double riccati_relative_residual(const Matrix& A, const Matrix& B, const Matrix& Q,
                                 const Matrix& R, const Matrix& P);

}  // namespace ncsmac
