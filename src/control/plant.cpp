#include "ncsmac/control/plant.hpp"

#include <fmt/format.h>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {

Matrix noise_factor(const Matrix& sigma) {
  const Eigen::LDLT<Matrix> ldlt(sigma);
  const Vector d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  const Matrix lower = ldlt.matrixL();
  // Σ = Pᵀ L D Lᵀ P. F = Pᵀ L √D P also has F Fᵀ = Σ and, for a diagonal Σ (L = I), is √Σ
  // itself, so each noise entry comes from "its own" standard normal.
  const Eigen::PermutationMatrix<Eigen::Dynamic> P(ldlt.transpositionsP());
  const Matrix factor = lower * d.asDiagonal();
  return P.transpose() * factor * P;
}

Plant::Plant(const LtiSystem& system, NoiseStream noise, const Vector& initial_state)
    : rng_(noise),
      state_(initial_state),
      noise_(Vector::Zero(system.state_dim())),
      A_(system.A()),
      B_(system.B()),
      F_(noise_factor(system.sigma())),
      next_(system.state_dim()),
      standard_normal_(system.state_dim()) {
  if (initial_state.size() != system.state_dim()) {
    throw ModelError("initial_state", fmt::format("must have {} entries, has {}",
                                                  system.state_dim(), initial_state.size()));
  }
  if (A_.rows() == 1 && B_.cols() == 1) {
    scalar_ = true;
    a_ = A_(0, 0);
    b_ = B_(0, 0);
    f_ = F_(0, 0);
  }
}

void Plant::advance(const Vector& input) {
  if (scalar_) {
    advance_scalar(input(0));
    return;
  }
  for (Eigen::Index i = 0; i < standard_normal_.size(); ++i) standard_normal_(i) = rng_.normal();
  noise_.noalias() = F_ * standard_normal_;
  next_.noalias() = A_ * state_;
  next_.noalias() += B_ * input;
  next_ += noise_;
  state_.swap(next_);
  ++step_;
}

}  // namespace ncsmac
