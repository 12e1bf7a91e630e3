// The shared matrix checks: each names its field, tolerances are relative to the matrix.
#include "ncsmac/control/model_checks.hpp"

#include <gtest/gtest.h>
#include <limits>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

// The field a check rejects with, or "" when it accepts.
template <typename Check>
std::string rejected(Check check) {
  try {
    check();
  } catch (const ModelError& e) {
    return e.field();
  }
  return "";
}

TEST(ModelChecks, ShapeAndFiniteness) {
  EXPECT_EQ(rejected([] { require_shape("A", Matrix::Zero(2, 3), 2, 2); }), "A");
  EXPECT_EQ(rejected([] { require_shape("A", Matrix::Zero(2, 2), 2, 2); }), "");
  Matrix bad = Matrix::Identity(2, 2);
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejected([&] { require_finite("Q", bad); }), "Q");
}

TEST(ModelChecks, SymmetryAndDefinitenessAreRelativeToTheMatrix) {
  // A 0.5 % asymmetry of tiny entries is rejected; rounding-level asymmetry is not.
  Matrix tiny = Matrix::Identity(2, 2) * 1e-7;
  tiny(0, 1) = 1e-7;
  tiny(1, 0) = 1.005e-7;
  EXPECT_EQ(rejected([&] { require_symmetric("sigma", tiny); }), "sigma");
  tiny(1, 0) = 1e-7 * (1 + 1e-15);
  EXPECT_EQ(rejected([&] { require_symmetric("sigma", tiny); }), "");
  // A negative variance far below 1 is still a negative variance.
  EXPECT_EQ(rejected([] { require_positive_semidefinite("sigma", Vector{{1e-6, -1e-10}}.asDiagonal()); }),
            "sigma");
  EXPECT_EQ(rejected([] { require_positive_semidefinite("sigma", Matrix::Zero(2, 2)); }), "");
  // A tiny positive definite weight is accepted, a singular one is not.
  EXPECT_EQ(rejected([] { require_positive_definite("R", Matrix::Constant(1, 1, 1e-10)); }), "");
  EXPECT_EQ(rejected([] { require_positive_definite("R", Matrix::Zero(1, 1)); }), "R");
}

}  // namespace
}  // namespace ncsmac
