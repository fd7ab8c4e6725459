#include "mjls/core/jump_linear_system.h"

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::core {
namespace {

MarkovChain TwoModes() {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  return MarkovChain(P);
}

using test::ExpectInvalid;

TEST(JumpLinearSystemTest, ReportsSizes) {
  const JumpLinearSystem system(TwoModes(), {Eigen::MatrixXd::Identity(3, 3), 2 * Eigen::MatrixXd::Identity(3, 3)},
                                {Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Zero(3, 2)});
  EXPECT_EQ(system.num_modes(), 2);
  EXPECT_EQ(system.num_states(), 3);
  EXPECT_EQ(system.num_inputs(), 2);
  EXPECT_FALSE(system.has_uncertainty());
  EXPECT_THROW(system.uncertainty(0), std::invalid_argument);
}

TEST(JumpLinearSystemTest, RefusesInconsistentModels) {
  const Eigen::MatrixXd I3 = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(3, 1);
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3}, {b, b}); }, "F: expected one matrix per mode (2)");
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, Eigen::MatrixXd::Identity(2, 2)}, {b, b}); },
                "F of mode 2: expected 3x3, got 2x2");
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, I3}, {b, Eigen::MatrixXd::Ones(2, 1)}); },
                "B of mode 2: expected 3x1, got 2x1");
  Eigen::MatrixXd inf = I3;
  inf(0, 0) = std::numeric_limits<double>::infinity();
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, inf}, {b, b}); }, "F of mode 2: expected finite");
  const ModeUncertainty good{Eigen::MatrixXd::Ones(3, 1), Eigen::MatrixXd::Ones(1, 3), Eigen::MatrixXd::Ones(1, 1)};
  ModeUncertainty bad_h = good;
  bad_h.H = Eigen::MatrixXd::Ones(2, 1);
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, I3}, {b, b}, {good, bad_h}); },
                "H of mode 2: expected 3x1, got 2x1");
  ModeUncertainty bad_ef = good;
  bad_ef.E_F = Eigen::MatrixXd::Ones(1, 2);
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, I3}, {b, b}, {bad_ef, good}); },
                "E_F of mode 1: expected 1x3, got 1x2");
  ModeUncertainty bad_eb = good;
  bad_eb.E_B = Eigen::MatrixXd::Ones(2, 1);
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, I3}, {b, b}, {good, bad_eb}); },
                "E_B of mode 2: expected 1x1, got 2x1");
  ExpectInvalid([&] { JumpLinearSystem(TwoModes(), {I3, I3}, {b, b}, {good}); },
                "uncertainty: expected one matrix per mode (2)");
}

TEST(QuadraticWeightsTest, RefusesInvalidWeights) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_NO_THROW(QuadraticWeights({I2, Eigen::MatrixXd::Zero(2, 2)}, {r, r}));  // Q = 0 is PSD
  Eigen::MatrixXd asym = I2;
  asym(0, 1) = 0.5;
  ExpectInvalid([&] { QuadraticWeights({I2, asym}, {r, r}); }, "Q of mode 2: expected a symmetric matrix");
  ExpectInvalid([&] { QuadraticWeights({-I2, I2}, {r, r}); }, "Q of mode 1: expected positive semidefinite");
  ExpectInvalid([&] { QuadraticWeights({I2, I2}, {r, Eigen::MatrixXd::Zero(1, 1)}); },
                "R of mode 2: expected positive definite");
  ExpectInvalid([&] { QuadraticWeights({I2, I2}, {r}); }, "R: expected one matrix per mode (2)");
  const QuadraticWeights psd({I2, Eigen::MatrixXd::Zero(2, 2)}, {r, r});
  ExpectInvalid([&] { psd.CheckQPositiveDefinite(); }, "Q of mode 2: expected positive definite");
  const JumpLinearSystem system(TwoModes(), {Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(3, 3)},
                                {Eigen::MatrixXd::Ones(3, 1), Eigen::MatrixXd::Ones(3, 1)});
  ExpectInvalid([&] { psd.CheckCompatible(system); }, "Q of mode 1: expected 3x3, got 2x2");
}

TEST(JumpLinearSystemTest, ClosedLoopIsFPlusBK) {
  const JumpLinearSystem system(TwoModes(), {Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2)},
                                {Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 1)});
  Eigen::MatrixXd K(1, 2);
  K << 1.0, -2.0;
  const auto A = ClosedLoop(system, {K, K});
  Eigen::MatrixXd expected(2, 2);
  expected << 2.0, -2.0, 1.0, -1.0;
  EXPECT_TRUE(test::CompareMatrices(A[0], expected, 0.0));
  ExpectInvalid([&] { ClosedLoop(system, {K}); }, "K: expected one matrix per mode");
}

}  // namespace
}  // namespace mjls::core
