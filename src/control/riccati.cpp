#include "ncsmac/control/riccati.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <complex>
#include <fmt/format.h>
#include <limits>
#include <optional>

#include "ncsmac/control/ordered_schur.hpp"
#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

constexpr int kMaxDoublingSteps = 200;
constexpr double kConvergenceTolerance = 1e-13;
constexpr double kMaxRelativeResidual = 1e-8;
// The Schur method: how close to the unit circle (in modulus) a pencil eigenvalue may lie
// before the split into stable and unstable is not trusted. A Jordan block of size 2 on the
// circle (A = 1, Q = 0) splits under rounding by about √(ε‖pencil‖) ≈ 1e-8·√‖pencil‖, well
// inside this margin for the models here (‖pencil‖ up to ~1e4).
constexpr double kUnitCircleMargin = 1e-6;
constexpr int kMaxNewtonSteps = 8;
constexpr int kMaxSteinSquarings = 64;

using Complex = std::complex<double>;

// The checks every method makes first (see riccati.hpp); returns a factor of R.
Eigen::LLT<Matrix> check_problem(const Matrix& A, const Matrix& B, const Matrix& Q,
                                 const Matrix& R) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n) throw ModelError("A", "must be square and non-empty");
  if (B.rows() != n || B.cols() == 0) throw ModelError("B", fmt::format("must be {}xm", n));
  if (Q.rows() != n || Q.cols() != n) throw ModelError("Q", fmt::format("must be {}x{}", n, n));
  const Eigen::Index m = B.cols();
  if (R.rows() != m || R.cols() != m) throw ModelError("R", fmt::format("must be {}x{}", m, m));
  Eigen::LLT<Matrix> R_factor(R);
  if (R_factor.info() != Eigen::Success) throw ModelError("R", "must be positive definite");
  if (!is_stabilisable(A, B)) {
    throw ModelError("A, B",
                     "(A, B) is not stabilisable: a mode with |eigenvalue| >= 1 is not reachable "
                     "from the input, so no feedback gain can stabilise the loop");
  }
  return R_factor;
}

// L = (R + BᵀPB)⁻¹BᵀPA (paper eq. riccatisolution).
Matrix gain_of(const Matrix& A, const Matrix& B, const Matrix& R, const Matrix& P) {
  return (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
}

// Sets the residual and checks it and the closed loop, as every method's last step.
void finish(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
            RiccatiSolution& solution) {
  solution.relative_residual = riccati_relative_residual(A, B, Q, R, solution.P);
  if (!(solution.relative_residual <= kMaxRelativeResidual)) {
    throw ModelError("A, B, Q, R",
                     fmt::format("the Riccati solution's relative residual {:g} exceeds {:g}",
                                 solution.relative_residual, kMaxRelativeResidual));
  }
  const double closed_loop_radius = spectral_radius(A - B * gain_of(A, B, R, solution.P));
  if (!(closed_loop_radius < 1.0)) {
    throw ModelError("A, Q",
                     fmt::format("the Riccati solution does not stabilise the loop (spectral "
                                 "radius of A - BL is {:g}); is (A, Q^1/2) detectable?",
                                 closed_loop_radius));
  }
}

// X = FᵀXF + W for a stable F: X = Σ_j (Fᵀ)ʲ W Fʲ, summed by squaring (Smith's doubling:
// after s steps the partial sum has 2ˢ terms). nullopt when it does not settle.
std::optional<Matrix> solve_stein(Matrix F, const Matrix& W) {
  Matrix X = W;
  for (int step = 0; step < kMaxSteinSquarings; ++step) {
    const Matrix next = X + F.transpose() * X * F;
    F = F * F;
    const double change = (next - X).norm();
    X = 0.5 * (next + next.transpose());
    if (!X.allFinite()) return std::nullopt;
    if (change <= 1e-17 * std::max(1.0, X.norm())) return X;
  }
  return std::nullopt;
}

// P from the stable deflating subspace of the symplectic pencil (see riccati.hpp), before
// refinement.
Matrix schur_solution(const Matrix& A, const Matrix& B, const Matrix& Q,
                      const Eigen::LLT<Matrix>& R_factor) {
  const Eigen::Index n = A.rows();
  const Matrix G = B * R_factor.solve(B.transpose());
  Matrix L = Matrix::Zero(2 * n, 2 * n);
  L.topLeftCorner(n, n) = A;
  L.bottomLeftCorner(n, n) = -Q;
  L.bottomRightCorner(n, n) = Matrix::Identity(n, n);
  Matrix M = Matrix::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = Matrix::Identity(n, n);
  M.topRightCorner(n, n) = G;
  M.bottomRightCorner(n, n) = A.transpose();
  // L v = λ M v gives (L − μM)⁻¹ M v = v / (λ − μ). The shifts lie off the unit circle and
  // far from each other, so at most a few can be near an eigenvalue of the pencil; the best
  // conditioned one is used.
  double best_rcond = -1.0;
  double mu = 0.0;
  for (const double candidate : {-2.7, 3.3, -5.1, 7.9, -11.3}) {
    const double rcond = Eigen::PartialPivLU<Matrix>(L - candidate * M).rcond();
    if (rcond > best_rcond) {
      best_rcond = rcond;
      mu = candidate;
    }
  }
  const Matrix T = Eigen::PartialPivLU<Matrix>(L - mu * M).solve(M);
  // t = 1/(λ − μ) is stable, |λ| = |μ + 1/t| < 1, exactly when |1 + μt| < |t| (t = 0 is
  // λ = ∞: unstable). Modulus of λ for the margin check: |1 + μt| / |t|.
  const auto modulus_of_lambda = [mu](Complex t) {
    return std::abs(t) == 0.0 ? std::numeric_limits<double>::infinity()
                              : std::abs(1.0 + mu * t) / std::abs(t);
  };
  const OrderedSchur schur =
      ordered_complex_schur(T, [&](Complex t) { return modulus_of_lambda(t) < 1.0; });
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double modulus = modulus_of_lambda(schur.S(i, i));
    if (std::abs(modulus - 1.0) <= kUnitCircleMargin) {
      throw ModelError("A, Q",
                       fmt::format("no stabilising Riccati solution: the symplectic pencil has "
                                   "an eigenvalue of modulus {:.9g}, on the unit circle; is "
                                   "(A, Q^1/2) detectable on the unit circle?",
                                   modulus));
    }
  }
  if (schur.selected != n) {
    throw ModelError("A, B, Q, R",
                     fmt::format("the symplectic pencil has {} stable eigenvalues, not {}",
                                 schur.selected, n));
  }
  const Eigen::MatrixXcd U1 = schur.U.topLeftCorner(n, n);
  const Eigen::MatrixXcd U2 = schur.U.bottomLeftCorner(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> U1t(U1.transpose());
  if (!(U1t.rcond() > 1e-13)) {
    throw ModelError("A, B, Q, R",
                     "the stable subspace of the symplectic pencil is not of the form [I; P]");
  }
  // P U₁ = U₂. The subspace is real (its eigenvalues come in conjugate pairs), so P is real up
  // to rounding; the imaginary part is dropped.
  const Eigen::MatrixXcd P = U1t.solve(U2.transpose()).transpose();
  const Matrix real = P.real();
  return 0.5 * (real + real.transpose());
}

}  // namespace

const char* name(RiccatiMethod method) {
  switch (method) {
    case RiccatiMethod::doubling:
      return "doubling";
    case RiccatiMethod::schur:
      return "schur";
  }
  return "unknown";
}

bool is_stabilisable(const Matrix& A, const Matrix& B) {
  using Complex = std::complex<double>;
  using ComplexMatrix = Eigen::MatrixXcd;
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Matrix>(A, false).eigenvalues();
  const double scale = std::max({1.0, A.cwiseAbs().maxCoeff(), B.cwiseAbs().maxCoeff()});
  for (const Complex lambda : eigenvalues) {
    // Modes on or outside the unit circle must be controllable; a small margin keeps a mode
    // at |λ| = 1 − 1e-12 (numerically on the circle) in the test.
    if (std::abs(lambda) < 1.0 - 1e-9) continue;
    ComplexMatrix pencil(n, n + m);
    pencil.leftCols(n) = A.cast<Complex>() - lambda * ComplexMatrix::Identity(n, n);
    pencil.rightCols(m) = B.cast<Complex>();
    const Eigen::VectorXd singular = Eigen::JacobiSVD<ComplexMatrix>(pencil).singularValues();
    if (singular(n - 1) <= 1e-10 * scale) return false;
  }
  return true;
}

double riccati_relative_residual(const Matrix& A, const Matrix& B, const Matrix& Q,
                                 const Matrix& R, const Matrix& P) {
  const Matrix gain_term = (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P);
  const Matrix rhs = Q + A.transpose() * (P - P * B * gain_term) * A;
  return (P - rhs).norm() / std::max(1.0, P.norm());
}

RiccatiSolution solve_discrete_riccati_doubling(const Matrix& A, const Matrix& B,
                                                const Matrix& Q, const Matrix& R) {
  const Eigen::LLT<Matrix> R_factor = check_problem(A, B, Q, R);
  const Eigen::Index n = A.rows();

  // Doubling iteration: A_k → 0, G_k → controllability Gramian-like term, H_k → P.
  Matrix A_k = A;
  Matrix G_k = B * R_factor.solve(B.transpose());
  Matrix H_k = Q;
  const Matrix identity = Matrix::Identity(n, n);
  RiccatiSolution solution;
  solution.method = RiccatiMethod::doubling;
  bool converged = false;
  for (int step = 1; step <= kMaxDoublingSteps; ++step) {
    const Eigen::PartialPivLU<Matrix> W(identity + G_k * H_k);
    const Matrix W_inv_A = W.solve(A_k);
    const Matrix W_inv_G = W.solve(G_k);
    const Matrix H_next = H_k + A_k.transpose() * H_k * W_inv_A;
    G_k = G_k + A_k * W_inv_G * A_k.transpose();
    A_k = A_k * W_inv_A;
    const double change = (H_next - H_k).norm();
    H_k = 0.5 * (H_next + H_next.transpose());
    solution.iterations = step;
    if (!H_k.allFinite()) break;
    if (change <= kConvergenceTolerance * std::max(1.0, H_k.norm())) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    throw ModelError("A, B, Q, R",
                     fmt::format("the Riccati iteration did not converge in {} doubling steps",
                                 kMaxDoublingSteps));
  }
  solution.P = H_k;
  finish(A, B, Q, R, solution);
  return solution;
}

RiccatiSolution solve_discrete_riccati_schur(const Matrix& A, const Matrix& B, const Matrix& Q,
                                             const Matrix& R) {
  const Eigen::LLT<Matrix> R_factor = check_problem(A, B, Q, R);
  RiccatiSolution solution;
  solution.method = RiccatiMethod::schur;
  solution.P = schur_solution(A, B, Q, R_factor);
  // Newton's method on the DARE (Hewer): from a stabilising P, L = gain(P) is stabilising and
  // P' solves the Lyapunov (Stein) equation P' = (A − BL)ᵀP'(A − BL) + Q + LᵀRL; the iterates
  // stay stabilising and converge quadratically. Kept while the residual falls.
  double residual = riccati_relative_residual(A, B, Q, R, solution.P);
  for (int step = 1; step <= kMaxNewtonSteps && residual > 0.0; ++step) {
    const Matrix L = gain_of(A, B, R, solution.P);
    const Matrix closed = A - B * L;
    if (!(spectral_radius(closed) < 1.0)) break;
    const std::optional<Matrix> next = solve_stein(closed, Q + L.transpose() * R * L);
    if (!next) break;
    const double next_residual = riccati_relative_residual(A, B, Q, R, *next);
    if (!(next_residual < residual)) break;
    solution.P = *next;
    residual = next_residual;
    solution.iterations = step;
  }
  finish(A, B, Q, R, solution);
  return solution;
}

RiccatiSolution solve_discrete_riccati(const Matrix& A, const Matrix& B, const Matrix& Q,
                                       const Matrix& R) {
  check_problem(A, B, Q, R);  // a bad problem is reported once, as such
  try {
    return solve_discrete_riccati_doubling(A, B, Q, R);
  } catch (const ModelError&) {
    // Doubling did not converge or found a non-stabilising solution (an unstable mode
    // without state weight); the Schur method finds the stabilising one where it exists and
    // otherwise says why none does.
    return solve_discrete_riccati_schur(A, B, Q, R);
  }
}

}  // namespace ncsmac
