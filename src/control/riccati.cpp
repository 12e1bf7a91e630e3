#include "ncsmac/control/riccati.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <complex>
#include <fmt/format.h>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

constexpr int kMaxDoublingSteps = 200;
constexpr double kConvergenceTolerance = 1e-13;
constexpr double kMaxRelativeResidual = 1e-8;

}  // namespace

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

RiccatiSolution solve_discrete_riccati(const Matrix& A, const Matrix& B, const Matrix& Q,
                                       const Matrix& R) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n) throw ModelError("A", "must be square and non-empty");
  if (B.rows() != n || B.cols() == 0) throw ModelError("B", fmt::format("must be {}xm", n));
  if (Q.rows() != n || Q.cols() != n) throw ModelError("Q", fmt::format("must be {}x{}", n, n));
  const Eigen::Index m = B.cols();
  if (R.rows() != m || R.cols() != m) throw ModelError("R", fmt::format("must be {}x{}", m, m));
  const Eigen::LLT<Matrix> R_factor(R);
  if (R_factor.info() != Eigen::Success) throw ModelError("R", "must be positive definite");
  if (!is_stabilisable(A, B)) {
    throw ModelError("A, B",
                     "(A, B) is not stabilisable: a mode with |eigenvalue| >= 1 is not reachable "
                     "from the input, so no feedback gain can stabilise the loop");
  }

  // Doubling iteration: A_k → 0, G_k → controllability Gramian-like term, H_k → P.
  Matrix A_k = A;
  Matrix G_k = B * R_factor.solve(B.transpose());
  Matrix H_k = Q;
  const Matrix identity = Matrix::Identity(n, n);
  RiccatiSolution solution;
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
  solution.relative_residual = riccati_relative_residual(A, B, Q, R, solution.P);
  if (!(solution.relative_residual <= kMaxRelativeResidual)) {
    throw ModelError("A, B, Q, R",
                     fmt::format("the Riccati solution's relative residual {:g} exceeds {:g}",
                                 solution.relative_residual, kMaxRelativeResidual));
  }
  const Matrix L = (R + B.transpose() * solution.P * B).ldlt().solve(B.transpose() * solution.P * A);
  const double closed_loop_radius = spectral_radius(A - B * L);
  if (!(closed_loop_radius < 1.0)) {
    throw ModelError("A, Q",
                     fmt::format("the Riccati solution does not stabilise the loop (spectral "
                                 "radius of A - BL is {:g}); is (A, Q^1/2) detectable?",
                                 closed_loop_radius));
  }
  return solution;
}

}  // namespace ncsmac
