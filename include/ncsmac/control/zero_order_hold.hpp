// Zero-order-hold discretisation of a continuous-time model ẋ = A_c x + B_c u with the input
// held constant over each sampling period T:
//   A_d = e^{A_c T},  B_d = ∫₀ᵀ e^{A_c s} ds B_c,
// both read off one matrix exponential of the augmented matrix [A_c B_c; 0 0]·T.
#pragma once

#include "ncsmac/core/linalg.hpp"

namespace ncsmac {

struct DiscreteModel {
  Matrix A;
  Matrix B;
};

// Throws ModelError for non-square A_c, mismatched B_c, non-finite entries or T ≤ 0.
DiscreteModel zero_order_hold(const Matrix& A_continuous, const Matrix& B_continuous,
                              double sample_period_s);

}  // namespace ncsmac
