#include "mjls/core/discretization.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::core {
namespace {

using test::CompareMatrices;

// Scalar ẋ = a x + b u: F = e^{aT}, G = b (e^{aT} − 1)/a.
TEST(ZeroOrderHoldTest, ScalarClosedForm) {
  const double a = -3.0, b = 2.0, T = 0.1;
  const DiscretePair d = ZeroOrderHold(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b), T);
  EXPECT_NEAR(d.F(0, 0), std::exp(a * T), 1e-15);
  EXPECT_NEAR(d.G(0, 0), b * (std::exp(a * T) - 1.0) / a, 1e-15);
}

// Double integrator: F = [1 T; 0 1], G = [T²/2; T].
TEST(ZeroOrderHoldTest, DoubleIntegrator) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double T = 0.002;
  const DiscretePair d = ZeroOrderHold(A, B, T);
  Eigen::MatrixXd F(2, 2), G(2, 1);
  F << 1, T, 0, 1;
  G << T * T / 2, T;
  EXPECT_TRUE(CompareMatrices(d.F, F, 1e-15));
  EXPECT_TRUE(CompareMatrices(d.G, G, 1e-18));
}

// Harmonic oscillator: F is the rotation by ωT.
TEST(ZeroOrderHoldTest, OscillatorIsRotation) {
  const double w = 5.0, T = 0.3;
  Eigen::MatrixXd A(2, 2);
  A << 0, w, -w, 0;
  const DiscretePair d = ZeroOrderHold(A, Eigen::MatrixXd::Zero(2, 1), T);
  Eigen::MatrixXd R(2, 2);
  R << std::cos(w * T), std::sin(w * T), -std::sin(w * T), std::cos(w * T);
  EXPECT_TRUE(CompareMatrices(d.F, R, 1e-13));
}

TEST(ZeroOrderHoldTest, RefusesBadInput) {
  EXPECT_THROW(ZeroOrderHold(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1), 0.1), std::invalid_argument);
  EXPECT_THROW(ZeroOrderHold(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 1), 0.1), std::invalid_argument);
  EXPECT_THROW(ZeroOrderHold(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(ZeroOrderHold(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace mjls::core
