#include "mjls/core/markov_chain.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace mjls::core {
namespace {

using test::CompareMatrices;

TEST(MarkovChainTest, AcceptsRowStochasticMatrix) {
  Eigen::MatrixXd P(2, 2);
  P << 0.6, 0.4, 0.4, 0.6;
  const MarkovChain chain(P);
  EXPECT_EQ(chain.num_modes(), 2);
  EXPECT_DOUBLE_EQ(chain.p(0, 1), 0.4);
}

TEST(MarkovChainTest, StationaryDistributionSolvesBalance) {
  Eigen::MatrixXd P(3, 3);
  P << 0.5, 0.3, 0.2, 0.1, 0.8, 0.1, 0.25, 0.25, 0.5;
  const MarkovChain chain(P);
  const Eigen::VectorXd pi = chain.StationaryDistribution();
  EXPECT_NEAR(pi.sum(), 1.0, 1e-14);
  // Residual of πᵀP = πᵀ.
  EXPECT_TRUE(CompareMatrices(P.transpose() * pi, pi, 1e-14));
  // Symmetric two-mode chain: π = (1/2, 1/2). Asymmetric: π = (b, a)/(a+b).
  Eigen::MatrixXd two(2, 2);
  two << 0.7, 0.3, 0.1, 0.9;
  const Eigen::VectorXd pi2 = MarkovChain(two).StationaryDistribution();
  EXPECT_NEAR(pi2(0), 0.1 / 0.4, 1e-14);
  EXPECT_NEAR(pi2(1), 0.3 / 0.4, 1e-14);
}

TEST(MarkovChainTest, RejectsInvalidMatrices) {
  EXPECT_THROW(MarkovChain(Eigen::MatrixXd(0, 0)), std::invalid_argument);
  EXPECT_THROW(MarkovChain(Eigen::MatrixXd::Constant(2, 3, 1.0 / 3)), std::invalid_argument);
  Eigen::MatrixXd negative(2, 2);
  negative << 1.2, -0.2, 0.5, 0.5;
  EXPECT_THROW(MarkovChain{negative}, std::invalid_argument);
  Eigen::MatrixXd not_stochastic(2, 2);
  not_stochastic << 0.6, 0.5, 0.4, 0.6;
  try {
    MarkovChain{not_stochastic};
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("transition: row 1"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd nan = Eigen::MatrixXd::Constant(2, 2, 0.5);
  nan(1, 1) = std::nan("");
  EXPECT_THROW(MarkovChain{nan}, std::invalid_argument);
  // 1e-12 relative: a row off by 1e-11 is refused, one off by 1e-14 accepted.
  Eigen::MatrixXd almost(2, 2);
  almost << 0.6, 0.4 + 1e-11, 0.4, 0.6;
  EXPECT_THROW(MarkovChain{almost}, std::invalid_argument);
  almost(0, 1) = 0.4 + 1e-14;
  EXPECT_NO_THROW(MarkovChain{almost});
}

}  // namespace
}  // namespace mjls::core

namespace mjls::core {
namespace {

// A mean dwell in seconds is converted once to the chain per step: the dwell
// comes back (MeanDwell), the jumps keep the ratios of the off-diagonal
// entries, and the diagonal of the given matrix does not matter.
TEST(PerStepChainTest, HoldsTheDwellAndTheJumpRatios) {
  Eigen::MatrixXd J(3, 3);
  J << 0.6, 0.1, 0.3, 0.5, 0.0, 0.5, 0.0, 1.0, 0.0;
  const Eigen::Vector3d dwell(1.0, 0.25, 2.0);
  const double Ts = 0.002;
  const Eigen::MatrixXd P = PerStepChain(J, dwell, Ts);
  const MarkovChain chain(P);
  EXPECT_NEAR((MeanDwell(chain, Ts) - dwell).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(P(0, 0), 1.0 - Ts / 1.0, 1e-15);
  EXPECT_NEAR(P(0, 2) / P(0, 1), 3.0, 1e-12);
  EXPECT_NEAR(P(1, 0), P(1, 2), 1e-15);
  EXPECT_EQ(P(2, 0), 0.0);
  Eigen::MatrixXd other = J;
  other(0, 0) = 0.0;
  other.row(0) /= other.row(0).sum();
  EXPECT_NEAR((PerStepChain(other, dwell, Ts) - P).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  EXPECT_EQ(PerStepChain(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 3.0), Ts)(0, 0), 1.0);
  EXPECT_TRUE(std::isinf(MeanDwell(MarkovChain(Eigen::MatrixXd::Identity(2, 2)), Ts)(1)));
}

TEST(PerStepChainTest, RefusesWhatCannotBeAChain) {
  const Eigen::Matrix2d flip = (Eigen::Matrix2d() << 0.0, 1.0, 1.0, 0.0).finished();
  EXPECT_THROW(PerStepChain(flip, Eigen::Vector2d(1.0, 0.001), 0.002), std::invalid_argument);  // dwell < T_s
  EXPECT_THROW(PerStepChain(flip, Eigen::Vector3d(1.0, 1.0, 1.0), 0.002), std::invalid_argument);
  EXPECT_THROW(PerStepChain(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, 1.0), 0.002), std::invalid_argument);
  try {
    (void)PerStepChain(flip, Eigen::Vector2d(1.0, std::nan("")), 0.002, "simulation.mean_dwell");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.mean_dwell: mode 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mjls::core
