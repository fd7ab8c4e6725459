#include "mjls/core/jump_linear_system.h"

#include <cmath>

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

// The general weights (SciPy/MATLAB semantics): Q and R only symmetric, S n×m per mode, β in (0, 1];
// every message names the field and the mode (1-based).
TEST(QuadraticWeightsTest, GeneralWeightsValidateEachField) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Ones(1, 1), s = Eigen::MatrixXd::Ones(2, 1);
  const QuadraticWeights general = QuadraticWeights::General({-I2, I2}, {r, Eigen::MatrixXd::Zero(1, 1)}, {s, s}, 0.9);
  EXPECT_FALSE(general.is_standard());
  EXPECT_TRUE(general.has_cross_term());
  EXPECT_EQ(general.discount(), 0.9);
  EXPECT_TRUE(test::CompareMatrices(general.S(1), s, 0.0));
  // S = 0 and β = 1 with a PSD Q and a PD R are the paper's weights.
  const QuadraticWeights zero = QuadraticWeights::General({I2, I2}, {r, r}, {0 * s, 0 * s}, 1.0);
  EXPECT_TRUE(zero.is_standard());
  EXPECT_FALSE(zero.has_cross_term());
  EXPECT_EQ(zero.S(0).size(), 0);
  EXPECT_TRUE(QuadraticWeights({I2, I2}, {r, r}).is_standard());
  Eigen::MatrixXd asym = I2;
  asym(0, 1) = 0.5;
  ExpectInvalid([&] { (void)QuadraticWeights::General({I2, asym}, {r, r}); }, "Q of mode 2: expected a symmetric matrix");
  ExpectInvalid([&] { (void)QuadraticWeights::General({I2, I2}, {r, r}, {s, s.transpose()}); },
                "S of mode 2: expected 2x1, got 1x2");
  ExpectInvalid([&] { (void)QuadraticWeights::General({I2, I2}, {r, r}, {s}); }, "S: expected one matrix per mode (2)");
  Eigen::MatrixXd nan_s = s;
  nan_s(1, 0) = std::nan("");
  ExpectInvalid([&] { (void)QuadraticWeights::General({I2, I2}, {r, r}, {s, nan_s}); },
                "S of mode 2: expected finite entries");
  ExpectInvalid([&] { (void)QuadraticWeights::General({I2, I2}, {r, r}, {}, 0.0); },
                "discount: expected a number in (0, 1], got 0");
  ExpectInvalid([&] { (void)QuadraticWeights::General({I2, I2}, {r, r}, {}, 1.5); },
                "discount: expected a number in (0, 1], got 1.5");
  ExpectInvalid([&] { general.CheckStandard("the robust regulator"); },
                "S: the robust regulator supports no cross term");
  ExpectInvalid([&] { QuadraticWeights::General({I2, I2}, {r, r}, {}, 0.5).CheckStandard("X"); },
                "discount: X supports no discount (expected 1, got 0.5)");
  ExpectInvalid([&] { QuadraticWeights::General({I2, I2}, {r, -r}).CheckStandard("X"); },
                "R of mode 2: expected positive definite (X needs it)");
  const JumpLinearSystem system(TwoModes(), {I2, I2}, {Eigen::MatrixXd::Ones(2, 2), Eigen::MatrixXd::Ones(2, 2)});
  ExpectInvalid([&] { QuadraticWeights::General({I2, I2}, {I2, I2}, {s, s}).CheckCompatible(system); },
                "S of mode 1: expected 2x2, got 2x1");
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
