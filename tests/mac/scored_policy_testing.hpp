// Shared helpers of the ScoredPolicy tests (whittle_index_policy_test.cpp,
// max_weight_policy_test.cpp): a scalar loop's error model and a policy's score as a plain
// number.
#pragma once

#include <cmath>

#include "ncsmac/mac/scored_policy.hpp"

namespace ncsmac::mac::testing {

// x' = a x + w, Var w = sigma: MSE(h) = sigma (a^{2h} − 1)/(a² − 1) (eq. MSEage).
inline ErrorModel scalar_model(double a, double sigma = 1.0) {
  return ErrorModel(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, sigma));
}

// exp(log_score) of loop 1 at age Δ̃ = `age` with reliability `r`.
inline double score_of(const ScoredPolicy& policy, Step age, double r,
                       const ErrorModel* model = nullptr) {
  return std::exp(policy.log_score(LoopView{1, age, r, model}));
}

}  // namespace ncsmac::mac::testing
