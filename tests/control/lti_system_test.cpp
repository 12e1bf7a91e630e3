// Tests for src/control/lti_system.cpp: the model of paper eq. statespace is validated on
// construction, and every rejection is a ModelError whose field() names the bad matrix.
#include "ncsmac/control/lti_system.hpp"

#include <gtest/gtest.h>
#include <limits>
#include <string>

#include "ncsmac/core/config_error.hpp"

namespace ncsmac {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A valid 2-state, 1-input model; each test breaks one matrix.
struct Parts {
  Matrix A = (Matrix(2, 2) << 1.0, 0.1, 0.0, 1.0).finished();
  Matrix B = (Matrix(2, 1) << 0.0, 0.1).finished();
  Matrix sigma = (Matrix(2, 2) << 0.2, 0.05, 0.05, 0.1).finished();
  Matrix Q = Matrix::Identity(2, 2);
  Matrix R = Matrix::Identity(1, 1);
  LtiSystem make() const { return LtiSystem(A, B, sigma, Q, R); }
};

// The field named by the ModelError the construction throws, or "" when it does not throw.
std::string rejected_field(const Parts& parts) {
  try {
    parts.make();
  } catch (const ModelError& e) {
    return e.field();
  }
  return "";
}

TEST(LtiSystem, StoresValidModel) {
  const Parts parts;
  const LtiSystem system = parts.make();
  EXPECT_EQ(system.state_dim(), 2);
  EXPECT_EQ(system.input_dim(), 1);
  EXPECT_EQ(system.A(), parts.A);
  EXPECT_EQ(system.B(), parts.B);
  EXPECT_EQ(system.sigma(), parts.sigma);
  EXPECT_EQ(system.Q(), parts.Q);
  EXPECT_EQ(system.R(), parts.R);
}

TEST(LtiSystem, SymmetrisesWeightsWithinTolerance) {
  // An asymmetry of 1e-12 (below the 1e-9 relative tolerance, e.g. from printing) is
  // accepted and the stored matrices are exactly symmetric.
  Parts parts;
  parts.sigma(0, 1) += 1e-12;
  parts.Q(1, 0) += 1e-12;
  const LtiSystem system = parts.make();
  EXPECT_EQ(system.sigma(), system.sigma().transpose());
  EXPECT_EQ(system.Q(), system.Q().transpose());
  EXPECT_NEAR(system.sigma()(0, 1), 0.05 + 0.5e-12, 1e-16);
}

TEST(LtiSystem, RejectsWrongDimensions) {
  {
    Parts p;
    p.A = Matrix(0, 0);
    EXPECT_EQ(rejected_field(p), "A");
  }
  {
    Parts p;
    p.A = Matrix::Identity(2, 3);
    EXPECT_EQ(rejected_field(p), "A");
  }
  {
    Parts p;
    p.B = Matrix::Ones(3, 1);
    EXPECT_EQ(rejected_field(p), "B");
  }
  {
    Parts p;
    p.B = Matrix(2, 0);
    EXPECT_EQ(rejected_field(p), "B");
  }
  {
    Parts p;
    p.sigma = Matrix::Identity(3, 3);
    EXPECT_EQ(rejected_field(p), "sigma");
  }
  {
    Parts p;
    p.Q = Matrix::Identity(2, 1);
    EXPECT_EQ(rejected_field(p), "Q");
  }
  {
    Parts p;
    p.R = Matrix::Identity(2, 2);  // B has one column
    EXPECT_EQ(rejected_field(p), "R");
  }
}

TEST(LtiSystem, RejectsNanAndInfinity) {
  for (double bad : {kNan, kInf, -kInf}) {
    {
      Parts p;
      p.A(1, 0) = bad;
      EXPECT_EQ(rejected_field(p), "A") << bad;
    }
    {
      Parts p;
      p.B(0, 0) = bad;
      EXPECT_EQ(rejected_field(p), "B") << bad;
    }
    {
      Parts p;
      p.sigma(1, 1) = bad;
      EXPECT_EQ(rejected_field(p), "sigma") << bad;
    }
    {
      Parts p;
      p.Q(0, 0) = bad;
      EXPECT_EQ(rejected_field(p), "Q") << bad;
    }
    {
      Parts p;
      p.R(0, 0) = bad;
      EXPECT_EQ(rejected_field(p), "R") << bad;
    }
  }
}

TEST(LtiSystem, RejectsNonSymmetricMatrices) {
  {
    Parts p;
    p.sigma(0, 1) = 0.06;  // (1, 0) stays 0.05
    EXPECT_EQ(rejected_field(p), "sigma");
  }
  {
    Parts p;
    p.Q(0, 1) = 0.5;
    EXPECT_EQ(rejected_field(p), "Q");
  }
  {
    Parts p;
    p.B = Matrix::Identity(2, 2);
    p.R = (Matrix(2, 2) << 2.0, 0.5, 0.0, 2.0).finished();  // positive definite symmetric part
    EXPECT_EQ(rejected_field(p), "R");
  }
}

TEST(LtiSystem, RejectsIndefiniteCovarianceAndStateWeight) {
  {
    // Symmetric with eigenvalues 0.5 ± 1 (determinant < 0), positive diagonal.
    Parts p;
    p.sigma = (Matrix(2, 2) << 0.5, 1.0, 1.0, 0.5).finished();
    EXPECT_EQ(rejected_field(p), "sigma");
  }
  {
    Parts p;
    p.Q = Vector{{1.0, -0.1}}.asDiagonal();
    EXPECT_EQ(rejected_field(p), "Q");
  }
}

TEST(LtiSystem, RejectsInputWeightThatIsNotPositiveDefinite) {
  for (double r : {0.0, -1.0}) {
    Parts p;
    p.R = Matrix::Constant(1, 1, r);
    EXPECT_EQ(rejected_field(p), "R") << r;
  }
  // Positive semi-definite but singular: the gain inverts R + BᵀPB, so R must be definite.
  Parts p;
  p.B = Matrix::Identity(2, 2);
  p.R = (Matrix(2, 2) << 1.0, 1.0, 1.0, 1.0).finished();
  EXPECT_EQ(rejected_field(p), "R");
}

TEST(LtiSystem, AcceptsSingularCovarianceAndZeroStateWeight) {
  // Σ = v vᵀ (rank 1) is a valid noise covariance: noise along v only.
  Parts p;
  const Vector v{{0.3, -0.4}};
  p.sigma = v * v.transpose();
  p.Q = Matrix::Zero(2, 2);
  EXPECT_EQ(rejected_field(p), "");
  p.sigma = Matrix::Zero(2, 2);  // noiseless
  EXPECT_EQ(rejected_field(p), "");
}

// The source describes its 1e-9 tolerance for symmetry and definiteness as relative to the
// matrix ("symmetric to about 1e-16 of its largest entry"). The paper's pendulum Σ̃ has
// entries 5e-7..5e-5, so the checks must scale with the matrix, not stop at an absolute 1e-9.
TEST(LtiSystem, SmallScaleCovarianceIsCheckedRelatively) {
  {
    // A negative variance of 1e-4 of the largest one: indefinite by far more than 1e-9.
    Parts p;
    p.sigma = Vector{{1e-6, -1e-10}}.asDiagonal();
    EXPECT_EQ(rejected_field(p), "sigma");
  }
  {
    // Mirrored entries 1e-7 and 1.005e-7 differ by 0.5 %: not a symmetric matrix.
    Parts p;
    p.sigma = (Matrix(2, 2) << 1e-6, 1e-7, 1.005e-7, 1e-6).finished();
    EXPECT_EQ(rejected_field(p), "sigma");
  }
}

TEST(LtiSystem, SmallPositiveDefiniteInputWeightIsAccepted) {
  // R = 1e-10 (cheap control) is symmetric positive definite; relative to its own scale its
  // smallest eigenvalue is 1, far from singular.
  Parts p;
  p.R = Matrix::Constant(1, 1, 1e-10);
  EXPECT_EQ(rejected_field(p), "");
}

TEST(LtiSystem, ErrorIsAModelErrorWithMessage) {
  Parts p;
  p.sigma(0, 1) = 1.0;
  try {
    p.make();
    FAIL() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field(), "sigma");
    EXPECT_NE(std::string(e.what()).find("symmetric"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncsmac
