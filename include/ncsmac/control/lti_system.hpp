// A discrete-time linear time-invariant control loop (paper eq. statespace):
//   x[t+1] = A x[t] + B u[t] + w[t],   w ~ N(0, Σ),
// with LQR weights Q (state) and R (input) of the cost xᵀQx + uᵀRu (paper eq. lqg_cost).
// One step is one sampling period T_s.
#pragma once

#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

class LtiSystem {
 public:
  // Validates and stores the model; throws ModelError naming the field when
  //  - a matrix is empty or has wrong dimensions (A n×n, B n×m, Σ and Q n×n, R m×m),
  //  - an entry is NaN or infinite,
  //  - Σ or Q is not symmetric or not positive semi-definite (Σ may be singular),
  //  - R is not symmetric positive definite (the LQR gain inverts R + BᵀPB).
  LtiSystem(Matrix A, Matrix B, Matrix sigma, Matrix Q, Matrix R);

  const Matrix& A() const { return A_; }
  const Matrix& B() const { return B_; }
  const Matrix& sigma() const { return sigma_; }
  const Matrix& Q() const { return Q_; }
  const Matrix& R() const { return R_; }

  Eigen::Index state_dim() const { return A_.rows(); }
  Eigen::Index input_dim() const { return B_.cols(); }

 private:
  Matrix A_, B_, sigma_, Q_, R_;
};

}  // namespace ncsmac
